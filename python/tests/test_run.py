"""revmesh.run: the command's options as keyword arguments; frames and their fields."""

import meshio
import numpy as np
import pytest

import revmesh


def test_a_2d_run_with_a_trace_replays_against_its_first_frame(tmp_path):
    out = tmp_path / "out"
    r = revmesh.run(mesh="builtin:rect", steps=3, out=out, trace=tmp_path / "t.jsonl", frames=1)
    assert r["exit_code"] == 0 and r["summary"]["steps_completed"] == 3
    paths = r["paths"]
    assert len(paths["frames"]) == 4 and paths["final"].endswith("final.vtu") and "pvd" in paths
    start = revmesh.read_mesh(paths["frames"][0])
    verdict = revmesh.replay(start["points"], start["cells"], paths["trace"], reverse=True)
    assert verdict["valid"] and verdict["restored"] and verdict["start"]["vertices"] == len(start["points"])


def test_frames_carry_vertex_ids_displacement_and_named_cell_fields(tmp_path):
    r = revmesh.run(mesh="builtin:rect", steps=2, out=tmp_path, metric="dirichlet", threshold=3)
    m = meshio.read(r["paths"]["final"])
    ids = m.point_data["vertex_id"].ravel()
    assert ids.dtype.kind == "i" and len(set(ids)) == len(ids)
    assert np.array_equal(m.point_data["displacement"], m.points - m.point_data["material"])
    assert set(m.cell_data) == {"dirichlet_energy", "goodness"}
    e, g = m.cell_data["dirichlet_energy"][0], m.cell_data["goodness"][0]
    assert np.array_equal(g, -e) and (e >= 0).all()


def test_smoothing_ascent_is_on_by_default_and_can_be_turned_off(tmp_path):
    on = revmesh.run(mesh="builtin:bar", steps=20, out=tmp_path / "on", frames="none")
    assert on["exit_code"] == 0 and on["summary"]["smoothing_ascent"] is True
    off = revmesh.run(mesh="builtin:bar", steps=20, out=tmp_path / "off", frames="none",
                      smoothing_ascent=False)
    assert off["exit_code"] == 0 and off["summary"]["smoothing_ascent"] is False
    assert off["summary"]["totals"] != on["summary"]["totals"]


@pytest.mark.parametrize("fmt", ["msh", "mesh"])
def test_other_formats(tmp_path, fmt):
    r = revmesh.run(mesh="builtin:rect", steps=1, out=tmp_path, format=fmt)
    assert r["paths"]["final"].endswith("final." + fmt) and "pvd" not in r["paths"]
    assert all(f.endswith("." + fmt) for f in r["paths"]["frames"])
    m = revmesh.read_mesh(r["paths"]["final"])
    assert revmesh.check(m["points"], m["cells"], m["rest"])["valid"]
    if fmt == "msh":
        assert "quality" in meshio.read(r["paths"]["final"]).cell_data


def test_bad_options(tmp_path):
    with pytest.raises(ValueError, match="--format takes vtu, msh or mesh"):
        revmesh.run(mesh="builtin:rect", out=tmp_path, format="stl")
    with pytest.raises(ValueError, match="cannot open"):
        revmesh.run(mesh=tmp_path / "missing.vtu", out=tmp_path)
    with pytest.raises(TypeError, match="colour"):
        revmesh.run(colour="red")


def test_closing_sweep_is_on_by_default_and_can_be_turned_off(tmp_path):
    opts = dict(mesh="builtin:bar", deform="stretch", amount=1.7, steps=300, threshold=40.0,
                frames="none")
    on = revmesh.run(out=tmp_path / "on", **opts)
    assert on["exit_code"] == 0 and on["summary"]["closing_sweep"] is True
    off = revmesh.run(out=tmp_path / "off", closing_sweep=False, **opts)
    assert off["exit_code"] == 0 and off["summary"]["closing_sweep"] is False
    assert off["summary"]["totals"] != on["summary"]["totals"]
