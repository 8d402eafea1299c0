"""revmesh: an exact oracle for triangle and tetrahedral remeshing, from Python.

Everything here runs revmesh's C++ library (the extension ``revmesh._revmesh``); the
reports are those of the command line's ``--json`` output, as dicts.

- :func:`check` / :func:`check_mesh`: is this mesh valid (I1-I3)? As ``revmesh check``.
- :func:`replay`: is every line of this trace a valid operation (I1-I5)? As
  ``revmesh replay``, plus the mesh at the end.
- :class:`TraceWriter`: write such a trace from your own remesher.
- :func:`run`: ``revmesh run`` with its options as keyword arguments.
- :func:`generate`, :func:`delaunay`, :mod:`revmesh.strategies`: valid but nasty meshes
  for property tests (Hypothesis strategies in ``revmesh.strategies``).
- :func:`read_mesh`: any mesh file revmesh reads, as arrays.

Conventions: ``points`` is an n x 2 or n x 3 float array (a triangle mesh's third
coordinate must be exactly 0), ``cells`` an m x 3 (triangles) or m x 4 (tetrahedra)
integer array of 0-based vertex ids, positively oriented (counter-clockwise triangles;
tetrahedra (a, b, c, d) with det[b-a, c-a, d-a] > 0). ``rest`` (material positions) has
the shape of ``points``; without it, both spaces are ``points``. Every judgement is exact,
on the doubles given.
"""

import json
import os

import numpy as np

from . import _revmesh
from ._trace import TraceWriter

__all__ = [
    "check",
    "check_mesh",
    "replay",
    "TraceWriter",
    "run",
    "generate",
    "delaunay",
    "read_mesh",
    "trace_start",
    "MESH_KINDS",
]

#: The kinds of :func:`generate`.
MESH_KINDS = tuple(_revmesh.mesh_kinds)


def _arrays(points, cells, rest=None):
    points = np.asarray(points)
    cells = np.asarray(cells)
    if rest is not None:
        rest = np.asarray(rest)
    return points, cells, rest


def check(points, cells, rest=None, *, metric="quality", max_examples=5):
    """Judges a mesh against I1-I3, exactly, as ``revmesh check --json`` does.

    Returns the same dict as ``revmesh check --json``: ``valid``, ``exit_code`` (0 valid,
    1 invalid), ``dimension``, ``vertices``, ``elements``, ``orientation`` (``world``, and
    ``material`` when ``rest`` is given), ``violation_counts``, ``violations`` (each with
    ``invariant``, ``kind``, ``elements`` -- rows of ``cells`` --, ``vertices``,
    ``message``, and, where there are some, ``facets`` and ``exact``) and ``quality``.
    The first violation is the first of ``violations``.

    Raises ValueError for arrays that are not a mesh (shapes, dtypes, non-finite numbers,
    vertex ids out of range).
    """
    points, cells, rest = _arrays(points, cells, rest)
    return json.loads(_revmesh.check(points, cells, rest, metric, max_examples))


def _meshio_arrays(mesh):
    blocks = {b.type: b.data for b in mesh.cells}
    cells = [b.data for b in mesh.cells if b.type == "tetra"]
    if not cells:
        cells = [b.data for b in mesh.cells if b.type == "triangle"]
    if not cells:
        raise ValueError(
            "the mesh has no 'tetra' or 'triangle' cells (it has: %s)" % (", ".join(blocks) or "none")
        )
    return np.asarray(mesh.points), np.concatenate(cells)


def check_mesh(mesh, rest=None, **kwargs):
    """:func:`check` for a meshio mesh.

    The tetrahedra (or, without any, the triangles) of all cell blocks are checked, in
    block order: ``elements`` in the report index them so. ``rest`` is a meshio mesh or an
    array of material positions; without it, the mesh's point data ``material``, if it
    has some, gives the material positions.
    """
    points, cells = _meshio_arrays(mesh)
    if rest is None and "material" in mesh.point_data:
        rest = mesh.point_data["material"]
    elif rest is not None and hasattr(rest, "points"):
        rest = rest.points
    return check(points, cells, rest, **kwargs)


def _trace_text(trace):
    if isinstance(trace, (str, os.PathLike)):
        with open(trace, "r", encoding="utf-8") as f:
            return f.read(), os.fspath(trace)
    if isinstance(trace, TraceWriter):
        return "\n".join(trace.lines) + "\n", "<TraceWriter>"
    lines = []
    for line in trace:
        lines.append(line if isinstance(line, str) else json.dumps(line, allow_nan=False))
    return "\n".join(lines) + "\n", "<list>"


def replay(points, cells, trace, reverse=False, rest=None):
    """Replays a trace against a mesh, line by line, as ``revmesh replay --json`` does.

    ``trace`` is a path to a JSON Lines file, a list of lines (dicts, or JSON strings), or
    a :class:`TraceWriter` (its lines so far). With ``reverse``, every applied line is
    undone at the end and the start must come back bit for bit (I5).

    Returns the dict of ``revmesh replay --json`` -- ``valid``, ``exit_code`` (0 valid, 1 a
    line failed, 2 unreadable or written for another mesh), ``first_failure`` (with its
    1-based ``line``, ``op``, ``invariant``, ``kind``, ``elements`` named by their vertex
    ids, ``vertices``, ``message``, ``hint``, ``exact``, ``violations``), ``notes``,
    ``restored`` -- plus the mesh after the last valid line (or the start again, with
    ``reverse``), indexed by the trace's vertex ids: ``points`` and ``rest`` (one row per
    id; NaN for dead ids), ``alive`` (bool per id) and ``cells``.
    """
    points, cells, rest = _arrays(points, cells, rest)
    text, name = _trace_text(trace)
    report, world, material, alive, final_cells = _revmesh.replay(
        points, cells, rest, text, name, bool(reverse)
    )
    result = json.loads(report)
    result.update(points=world, rest=material, alive=alive, cells=final_cells)
    return result


def trace_start(points, cells, rest=None):
    """The start identity of a mesh, as a trace's header line names it.

    Returns ``{"vertices", "elements", "sha256", "header"}``, ``header`` being the whole
    first line ``{"revmesh_trace":1,"start":{...}}`` (docs/trace-format.md: the hash is
    over a canonical binary form of the arrays).
    """
    points, cells, rest = _arrays(points, cells, rest)
    return _revmesh.trace_start(points, cells, rest)


_RUN_OPTIONS = (
    "mesh deform amount steps move metric dirichlet_reference tet_harmonic threshold "
    "iterations smoothing_ascent closing_sweep verify no_control_mesh undo trace seed frames format out "
    "retry_rejected quiet"
).split()


def run(**options):
    """``revmesh run`` with its options as keyword arguments.

    The names are the command's, with ``_`` for ``-``: ``mesh`` (a file, or
    ``"builtin:bar"`` / ``"builtin:rect"``), ``deform``, ``amount``, ``steps``, ``move``,
    ``metric``, ``dirichlet_reference``, ``tet_harmonic``, ``threshold``, ``iterations``,
    ``smoothing_ascent`` (default True; False: the thesis's smoothing),
    ``closing_sweep`` (default True; False: the thesis's Algorithm 1), ``verify``, ``no_control_mesh``, ``undo``, ``trace``, ``seed``, ``frames`` (``"all"``,
    ``"none"`` or an int K), ``format`` (``"vtu"``, ``"msh"``, ``"mesh"``), ``out``
    (default ``"out/run"``), ``retry_rejected``, ``quiet`` (default True).

    Returns ``{"exit_code", "summary", "paths"}``: the command's exit code (0 ok, 1
    invalid input mesh, 3 an invariant violated inside revmesh, 4 a step ended with
    inverted elements), the parsed summary.json, and the paths written (``summary``,
    ``stats``, ``final``, ``frames``, and ``pvd``, ``trace``, ``restored`` where written).
    Raises ValueError for bad options or an unreadable mesh (the command's exit code 2),
    with its one-line message.
    """
    unknown = sorted(set(options) - set(_RUN_OPTIONS))
    if unknown:
        raise TypeError("run() got unexpected keyword arguments: " + ", ".join(unknown))
    if isinstance(options.get("frames"), int):
        options["frames"] = str(options["frames"])
    for key in ("mesh", "trace", "out"):
        if options.get(key) is not None:
            options[key] = os.fspath(options[key])
    code = _revmesh.run(options)
    out = options.get("out") or "out/run"
    fmt = options.get("format") or "vtu"
    paths = {"summary": os.path.join(out, "summary.json"), "stats": os.path.join(out, "stats.csv")}
    summary = None
    if os.path.exists(paths["summary"]):
        with open(paths["summary"], encoding="utf-8") as f:
            summary = json.load(f)
    final = os.path.join(out, "final." + fmt)
    if os.path.exists(final):
        paths["final"] = final
    frames_dir = os.path.join(out, "frames")
    paths["frames"] = (
        sorted(os.path.join(frames_dir, f) for f in os.listdir(frames_dir) if f.endswith("." + fmt))
        if os.path.isdir(frames_dir)
        else []
    )
    for key, path in (
        ("pvd", os.path.join(out, "run.pvd")),
        ("restored", os.path.join(out, "restored." + fmt)),
        ("trace", options.get("trace")),
    ):
        if path and os.path.exists(path):
            paths[key] = path
    return {"exit_code": code, "summary": summary, "paths": paths}


def generate(kind="delaunay", dim=2, n=8, seed=0, eps=2.0**-20, lattice=8):
    """A random valid mesh: ``(points, cells)``, material = world.

    Kinds (:data:`MESH_KINDS`), each in the unit square / cube:

    - ``grid``: an n x n (x n) structured grid;
    - ``delaunay``: the Delaunay mesh of the corners and n random points;
    - ``snapped``: the same with points on the lattice of spacing 1/lattice (exactly
      collinear, coplanar, cocircular, cospherical points);
    - ``cospherical``: lattice points exactly on one circle / sphere around its centre;
    - ``sliver`` (3D): four points eps from a plane on one circle -- a tetrahedron of
      volume ~eps; ``cap``: a point eps inside a boundary edge / face -- an element with an
      angle near 180 degrees; ``needle``: two points eps apart; each with n random points.

    The same arguments give the same mesh on every machine. Every mesh is checked valid
    before it is returned.
    """
    return _revmesh.generate(kind, int(dim), int(n), int(seed), float(eps), int(lattice))


def generate_from(kind, dim, points, eps=2.0**-20):
    """:func:`generate` with the extra points given (rows of ``dim`` coordinates; for
    ``cospherical``, a 1-D array of indices into the circle's / sphere's lattice points).
    Property-test strategies draw these so that shrinking simplifies them."""
    flat = np.asarray(points, dtype=float).ravel().tolist()
    return _revmesh.generate_from(kind, int(dim), flat, float(eps))


def delaunay(points):
    """The Delaunay mesh of ``points`` (n x 2 or n x 3): ``(points, cells)``, repeated
    points once, cells positively oriented. ValueError if the points are all on one line
    / plane."""
    return _revmesh.delaunay(np.asarray(points, dtype=float))


def read_mesh(path):
    """Reads any mesh file revmesh reads (.vtu, .vtk, .msh, .mesh, .node/.ele).

    Returns ``{"points", "cells", "rest", "cell_names"}``: ``rest`` is the material
    positions or None, ``cell_names`` what the file calls each cell (gmsh tags, Medit
    numbers, cell indices), which is how :func:`check`-style reports of the file name them.
    ValueError (one line, naming the file and line) for anything unreadable.
    """
    return _revmesh.read_mesh(os.fspath(path))
