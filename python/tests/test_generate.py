"""revmesh.generate / delaunay and the Hypothesis strategies."""

import numpy as np
import pytest
from hypothesis import HealthCheck, find, given, settings

import revmesh
from revmesh.strategies import meshes

CASES = [(k, d) for k in revmesh.MESH_KINDS for d in (2, 3) if not (k == "sliver" and d == 2)]


@pytest.mark.parametrize("kind,dim", CASES)
def test_every_kind_is_valid_and_deterministic(kind, dim):
    for seed in range(3):
        points, cells = revmesh.generate(kind, dim, n=5, seed=seed)
        assert points.shape[1] == dim and cells.shape[1] == dim + 1
        assert revmesh.check(points, cells)["valid"]
        again = revmesh.generate(kind, dim, n=5, seed=seed)
        assert np.array_equal(points, again[0]) and np.array_equal(cells, again[1])


@pytest.mark.parametrize("kind,dim,worst_below", [("sliver", 3, 1e-4), ("cap", 2, 1e-4), ("cap", 3, 1e-4), ("needle", 2, 1e-4), ("needle", 3, 1e-4)])
def test_near_degenerate_kinds_are_nasty(kind, dim, worst_below):
    for n in (0, 10, 40):
        points, cells = revmesh.generate(kind, dim, n=n, seed=7)
        assert revmesh.check(points, cells)["quality"]["worst"] < worst_below


def test_cospherical_points_are_exactly_on_one_sphere():
    points, cells = revmesh.generate("cospherical", 3, n=12, seed=1)
    r2 = (points**2).sum(axis=1)
    assert set(r2[r2 > 0]) == {81.0} and (r2 == 0).sum() == 1


def test_bad_arguments():
    with pytest.raises(ValueError, match="unknown mesh kind"):
        revmesh.generate("torus")
    with pytest.raises(ValueError, match="3D configuration"):
        revmesh.generate("sliver", 2)
    with pytest.raises(ValueError, match="do not span"):
        revmesh.delaunay([[0, 0], [1, 1], [2, 2]])


def test_delaunay_uses_repeated_points_once():
    points, cells = revmesh.delaunay([[0, 0], [1, 0], [0, 1], [1, 0]])
    assert len(points) == 3 and len(cells) == 1


@settings(max_examples=60, deadline=None, suppress_health_check=list(HealthCheck), database=None)
@given(meshes(max_cells=30))
def test_drawn_meshes_are_valid_and_small(m):
    assert len(m.cells) <= 30
    assert revmesh.check(m.points, m.cells)["valid"]


def test_failing_examples_shrink_to_small_meshes():
    # The smallest 3D mesh with a tetrahedron of quality below 1e-3.
    found = find(
        meshes(dim=3, max_cells=200),
        lambda m: revmesh.check(m.points, m.cells)["quality"]["worst"] < 1e-3,
        settings=settings(max_examples=500, database=None, suppress_health_check=list(HealthCheck)),
    )
    assert revmesh.check(found.points, found.cells)["quality"]["worst"] < 1e-3
    assert len(found.points) <= 10, found
