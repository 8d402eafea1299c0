"""revmesh.replay and TraceWriter: the content of `revmesh replay --json`, the header line,
2D positions with z = 0, exact values, hints."""

import hashlib
import json

import numpy as np
import pytest

import revmesh

# Two unit squares (docs/trace-format.md).
POINTS = np.array([[0, 0], [1, 0], [2, 0], [0, 1], [1, 1], [2, 1]], float)
CELLS = np.array([[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4]])
FLIP = {"op": "flip", "remove": [[0, 1, 4], [0, 4, 3]], "add": [[0, 1, 3], [1, 4, 3]]}


def test_a_list_of_dicts_and_the_final_mesh():
    r = revmesh.replay(POINTS, CELLS, [FLIP])
    assert r["valid"] and r["exit_code"] == 0 and r["first_failure"] is None
    assert sorted(map(tuple, r["cells"].tolist())) == [(0, 1, 3), (1, 2, 5), (1, 4, 3), (1, 5, 4)]
    assert r["alive"].all() and (r["points"] == POINTS).all() and (r["rest"] == POINTS).all()
    back = revmesh.replay(POINTS, CELLS, [FLIP], reverse=True)
    assert back["restored"] is True and sorted(map(tuple, back["cells"].tolist())) == sorted(
        map(tuple, CELLS.tolist())
    )


def test_a_measure_failure_has_decimals_in_the_message_and_fractions_beside_it():
    bad = {"op": "contraction", "remove": [[0, 1, 4], [0, 4, 3]], "add": [[1, 4, 3]]}
    f = revmesh.replay(POINTS, CELLS, [FLIP, FLIP | {"op": "flip"}, bad][2:])["first_failure"]
    assert (f["line"], f["invariant"], f["kind"]) == (1, "I4", "measure_changed_world")
    assert "from 1 to 0.5 (by -0.5)" in f["message"] and "/" not in f["message"]
    assert f["exact"] == {"before": "1/1", "after": "1/2", "change": "-1/2"}
    # boundary_changed names the facets
    assert any("boundary facets (0 1), (0 3) were replaced by (1 3)" in v for v in f["violations"])


def test_elements_are_named_by_their_vertices():
    # Flipping into a non-convex quad inverts a triangle.
    points = POINTS.copy()
    points[4] = [0.3, 0.3]
    r = revmesh.replay(points, CELLS, [FLIP])
    f = r["first_failure"]
    assert f["invariant"] in ("I1", "I2") and f["elements"] and all(len(e) == 3 for e in f["elements"])
    assert "element (" in f["message"]


def test_2d_positions_may_carry_z_exactly_0():
    line = {"op": "deform", "moved": [{"id": 5, "world": [2.5, 1.25, 0.0], "material": [2, 1, -0.0]}]}
    assert revmesh.replay(POINTS, CELLS, [line])["valid"]
    line["moved"][0]["world"][2] = 0.5
    r = revmesh.replay(POINTS, CELLS, [line])
    assert r["exit_code"] == 2 and "third coordinate must be exactly 0" in r["error"]["message"]


def test_one_based_ids_get_a_hint():
    points, cells = revmesh.generate("grid", 2, 3)
    stored = {tuple(sorted(c)) for c in cells.tolist()}
    c = next(c for c in cells.tolist() if tuple(sorted(v + 1 for v in c)) not in stored and max(c) + 1 < len(points))
    r = revmesh.replay(points, cells, [{"op": "flip", "remove": [[v + 1 for v in c]], "add": []}])
    f = r["first_failure"]
    assert f["kind"] == "no_such_element" and "0-based" in f["hint"]
    assert "(%d %d %d) is in the mesh" % tuple(c) in f["hint"]


def test_the_header_ties_a_trace_to_its_start_mesh(tmp_path):
    path = tmp_path / "t.jsonl"
    with revmesh.TraceWriter(path, POINTS, CELLS) as w:
        w.flip(remove=[[4, 0, 1], [3, 0, 4]], add=[[0, 1, 3], [1, 4, 3]])  # any rotation
    lines = path.read_text().splitlines()
    header = json.loads(lines[0])
    assert header["revmesh_trace"] == 1 and header["start"]["vertices"] == 6
    assert json.loads(lines[1])["remove"] == [[0, 1, 4], [0, 4, 3]]  # as stored
    r = revmesh.replay(POINTS, CELLS, path)
    assert r["valid"] and r["start"] == header["start"]
    other = POINTS.copy()
    other[5] = [2, 1.5]
    r = revmesh.replay(other, CELLS, path)
    f = r["first_failure"]
    assert (r["exit_code"], f["line"], f["kind"]) == (2, 1, "wrong_start_mesh")
    assert "written for another mesh" in f["message"] and "same counts" in f["message"]


def test_the_start_hash_is_the_documented_canonical_form():
    # docs/trace-format.md: "revmesh-start 1 D n m\n", world, material (float64 LE, -0 as
    # +0), elements (int64 LE).
    points = POINTS.copy()
    points[0, 0] = -0.0
    rest = POINTS * 2
    text = b"revmesh-start 1 2 6 4\n"
    canonical = text + (points + 0.0).astype("<f8").tobytes() + (rest + 0.0).astype("<f8").tobytes()
    canonical += CELLS.astype("<i8").tobytes()
    start = revmesh.trace_start(points, CELLS, rest)
    assert start["sha256"] == hashlib.sha256(canonical).hexdigest()
    assert start["header"] == json.dumps(
        {"revmesh_trace": 1, "start": {"vertices": 6, "elements": 4, "sha256": start["sha256"]}},
        separators=(",", ":"),
    )


def test_trace_writer_ids_and_orientation():
    w = revmesh.TraceWriter(None, POINTS, CELLS)
    v = w.insertion(remove=[[0, 4, 3]], add=[[0, 4, 6], [4, 3, 6], [3, 0, 6]],
                    world=[1 / 3, 2 / 3], material=np.array([1 / 3, 2 / 3, 0.0]))
    assert v == 6
    w.smoothing({6: ([0.3, 0.6], [0.3, 0.6])})
    w.deform({5: [2.5, 1.25]})
    line = json.loads(w.lines[1])
    assert line["new_vertices"] == [{"id": 6, "world": [1 / 3, 2 / 3], "material": [1 / 3, 2 / 3]}]
    r = revmesh.replay(POINTS, CELLS, w, reverse=True)
    assert r["valid"] and r["restored"] and r["lines"] == 4
    with pytest.raises(ValueError, match="finite"):
        w.deform({1: [np.inf, 0]})
    with pytest.raises(ValueError, match="needs an id"):
        revmesh.TraceWriter(None).insertion([[0, 1, 2]], [], [0, 0], [0, 0])


def test_trace_writer_writes_the_file_only_when_closed(tmp_path):
    path = tmp_path / "t.jsonl"
    w = revmesh.TraceWriter(path, POINTS, CELLS)
    w.flip(remove=[[0, 1, 4], [0, 4, 3]], add=[[0, 1, 3], [1, 4, 3]])
    assert not path.exists()
    w.close()
    assert len(path.read_text().splitlines()) == 2
    w2 = revmesh.TraceWriter(tmp_path / "u.jsonl", POINTS, CELLS)
    w2.abandon()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.jsonl"]


def test_an_unreadable_trace_file_is_an_error_object(tmp_path):
    p = tmp_path / "junk.jsonl"
    p.write_text('{"op":\n')
    r = revmesh.replay(POINTS, CELLS, p)
    assert r["exit_code"] == 2 and r["error"]["kind"] == "unreadable" and r["error"]["line"] == 1
