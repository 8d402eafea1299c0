"""Differential use of the oracle: a small Python remesher of its own
(docs/examples/python/remesher.py: flips, contractions, smoothing, 2-3 flips, against numpy
arrays) writes its operations through TraceWriter and revmesh.replay judges them. Each
planted bug must be named at the line where the remesher made it, with the right
invariant and kind; without bugs, the same operations are valid."""

import numpy as np
import pytest

import revmesh
import remesher as R

# Two unit squares side by side, cut along their rising diagonals (docs/trace-format.md):
#   3-----4-----5
#   |   / |   / |
#   0-----1-----2
SQUARES = (
    np.array([[0, 0], [1, 0], [2, 0], [0, 1], [1, 1], [2, 1]], float),
    [(0, 1, 4), (0, 4, 3), (1, 2, 5), (1, 5, 4)],
)
# A dart: the quad around edge 0-1 is not convex.
DART = (np.array([[0, 0], [1, 0], [-0.5, 0.75], [-0.5, -0.25]]), [(0, 1, 2), (1, 0, 3)])
# A fan of six triangles around the interior vertex 6 of a hexagon-ish patch.
FAN = (
    np.array([[0, 0], [2, 0], [3, 1.5], [2, 3], [0, 3], [-1, 1.5], [1.2, 1.4]]),
    [(0, 1, 6), (1, 2, 6), (2, 3, 6), (3, 4, 6), (4, 5, 6), (5, 0, 6)],
)
# Two tetrahedra on the face (0 1 2), apexes 3 above and 4 below.
TETS = (
    np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0.2, 0.2, 1], [0.3, 0.3, -1]], float),
    [(0, 1, 2, 3), (0, 2, 1, 4)],
)


def run(mesh, ops, bugs=()):
    points, cells = mesh
    w = revmesh.TraceWriter(None, points, np.array(cells))
    r = R.ToyRemesher(points, cells, w, bugs)
    kept = [op(r) for op in ops]
    return r, w, revmesh.replay(points, np.array(cells), w, reverse=True), kept


# (bug, mesh, operations, invariant, kind)
CASES = [
    ("no_convexity", DART, [lambda r: r.flip(0, 1)], "I1", "inverted_material"),
    ("clockwise", SQUARES, [lambda r: r.flip(0, 4, force=True)], "I1", "inverted_material"),
    ("corner_contraction", FAN, [lambda r: r.contract(0, 1, force=True)], "I4",
     "measure_changed_world"),
    ("keep_one", FAN, [lambda r: r.contract(6, 0, force=True)], "I4", "measure_changed_world"),
    ("boundary_smoothing", FAN, [lambda r: r.smooth(0, force=True)], "I4",
     "boundary_vertex_moved"),
    ("flip23_orientation", TETS, [lambda r: r.flip23((0, 1, 2, 3), (0, 2, 1, 4))], "I1",
     "inverted_material"),
]


@pytest.mark.parametrize("bug,mesh,ops,invariant,kind", CASES, ids=[c[0] for c in CASES])
def test_each_planted_bug_is_named_at_its_line(bug, mesh, ops, invariant, kind):
    r, w, verdict, kept = run(mesh, ops, {bug})
    assert r.bug_lines, "the bug was not triggered"
    f = verdict["first_failure"]
    assert not verdict["valid"] and verdict["exit_code"] == 1
    assert (f["line"], f["invariant"], f["kind"]) == (r.bug_lines[0], invariant, kind), f
    # Replay stops at the failing line and undoes it; with reverse the start is back.
    assert verdict["restored"] is True


@pytest.mark.parametrize("bug,mesh,ops,invariant,kind", CASES, ids=[c[0] for c in CASES])
def test_without_the_bug_the_same_operations_are_valid(bug, mesh, ops, invariant, kind):
    r, w, verdict, kept = run(mesh, ops)
    assert verdict["valid"], verdict["first_failure"]
    assert verdict["restored"] is True


def test_the_kept_operations_without_bugs_are_the_expected_ones():
    # Not a vacuous pass: the correct remesher keeps these operations.
    r, w, verdict, kept = run(SQUARES, [lambda r: r.flip(0, 4, force=True)])
    assert kept == [True] and verdict["valid"] and len(w.lines) == 2
    r, w, verdict, kept = run(FAN, [lambda r: r.contract(6, 0, force=True)])
    assert kept == [True] and verdict["valid"] and len(w.lines) == 2
    r, w, verdict, kept = run(TETS, [lambda r: r.flip23((0, 1, 2, 3), (0, 2, 1, 4))])
    assert kept == [True] and verdict["valid"] and verdict["notes"] == []


def test_one_based_ids_get_the_hint():
    r, w, verdict, kept = run(FAN, [lambda r: r.contract(6, 0, force=True)], {"one_based"})
    f = verdict["first_failure"]
    assert f["line"] == r.bug_lines[0] == 2
    # Vertex 6 + 1 is one past the last id: unreadable, with the hint.
    assert (verdict["exit_code"], f["kind"]) == (2, "unreadable"), f
    assert "0-based" in f["hint"]


def test_a_stretched_grid_run_is_valid_and_each_bug_is_caught_in_it():
    r, points, cells, verdicts = R.stretched_grid_demo()
    assert all(v["valid"] for v in verdicts) and len(verdicts) == 4
    assert verdicts[-1]["lines"] > 5  # operations were kept, not only deformations
    assert revmesh.check(np.array(r.world), np.array(r.cells), np.array(r.material))["valid"]
    for bug, kind in [("clockwise", "inverted_material"), ("keep_one", "measure_changed_world"),
                      ("boundary_smoothing", "boundary_vertex_moved")]:
        r, points, cells, verdicts = R.stretched_grid_demo({bug})
        f = verdicts[-1]["first_failure"]
        assert f is not None and f["line"] == r.bug_lines[0] and f["kind"] == kind, (bug, f)
