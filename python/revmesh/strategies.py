"""Hypothesis strategies for valid but nasty meshes (``python3-hypothesis``).

``meshes(dim=3, max_cells=60)`` draws a :class:`Mesh` -- ``points``, ``cells``, ``kind``
-- from the kinds of :func:`revmesh.generate`: structured grids, Delaunay meshes of
points on a dyadic lattice (exactly collinear, coplanar, cocircular and cospherical
configurations are common), lattice points on one circle / sphere, and slivers, caps and
needles at a distance of 2^-k. Every drawn mesh is valid (revmesh checks it exactly).

What Hypothesis draws are the small choices behind the mesh -- the kind, grid sizes,
lattice points, the exponent k -- so a failing example shrinks to few points, small
coordinates, a mild k and the first kinds, i.e. to a small mesh.

Example::

    from hypothesis import given
    import revmesh
    from revmesh.strategies import meshes

    @given(meshes(dim=2, max_cells=40))
    def test_my_flip_keeps_the_mesh_valid(m):
        points, cells = my_flip(m.points, m.cells)
        assert revmesh.check(points, cells)["valid"]
"""

from typing import NamedTuple

import numpy as np
from hypothesis import assume
from hypothesis import strategies as st

from . import MESH_KINDS, generate, generate_from


class Mesh(NamedTuple):
    points: np.ndarray  # n x dim float64
    cells: np.ndarray  # m x (dim + 1) int64, positively oriented
    kind: str


# The order shrinking prefers: the plainest kinds first.
_KINDS = ("grid", "snapped", "delaunay", "cap", "needle", "sliver", "cospherical")
assert set(_KINDS) == set(MESH_KINDS)


def _fits(mesh, max_cells):
    return max_cells is None or len(mesh[1]) <= max_cells


@st.composite
def meshes(draw, dim=None, max_cells=64, kinds=None, lattice=16):
    """A strategy of valid meshes (:class:`Mesh`).

    ``dim``: 2, 3 or None (either). ``max_cells``: at most this many elements (at least
    2 in 2D and 6 in 3D, a grid's smallest). ``kinds``: a subset of
    :data:`revmesh.MESH_KINDS`. ``lattice``: the drawn points are multiples of
    1/lattice (a power of two keeps them exact).
    """
    d = draw(st.sampled_from((2, 3))) if dim is None else dim
    if d not in (2, 3):
        raise ValueError("dim must be 2, 3 or None")
    allowed = [k for k in _KINDS if (kinds is None or k in kinds) and not (d == 2 and k == "sliver")]
    if not allowed:
        raise ValueError("no kind left to draw from")
    per_cell = 2 if d == 2 else 6
    if max_cells is not None and max_cells < per_cell:
        raise ValueError("max_cells is below the smallest mesh (2 triangles, 6 tetrahedra)")
    kind = draw(st.sampled_from(allowed))
    if kind == "grid":
        top = 1
        while top < 8 and (max_cells is None or per_cell * (top + 1) ** d <= max_cells):
            top += 1
        points, cells = generate("grid", d, draw(st.integers(1, top)))
        return Mesh(points, cells, kind)
    eps = 2.0 ** -draw(st.integers(3, 50))
    budget = 40 if max_cells is None else max_cells // (2 if d == 2 else 5)
    if kind == "cospherical":
        # Indices of lattice points on one circle / sphere (each comes with its antipode).
        extra = draw(st.lists(st.integers(0, 101), min_size=d, max_size=max(d, budget // 2)))
    else:
        coord = st.integers(0, lattice).map(lambda i: i / lattice)
        extra = draw(st.lists(st.tuples(*[coord] * d), max_size=budget))

    def build(points):
        shaped = np.array(points, dtype=float)
        return generate_from(kind, d, shaped if kind == "cospherical" else shaped.reshape(-1, d), eps)

    mesh = build(extra)
    # Too many elements: drop drawn points from the end until it fits.
    while not _fits(mesh, max_cells) and len(extra) > (d if kind == "cospherical" else 0):
        extra = extra[:-1]
        mesh = build(extra)
    assume(_fits(mesh, max_cells))
    return Mesh(mesh[0], mesh[1], kind)
