"""revmesh.check / check_mesh / read_mesh: the content of `revmesh check --json`."""

import json
import os
import subprocess

import meshio
import numpy as np
import pytest

import revmesh

BINARY = os.environ.get("REVMESH_BINARY_DIR", "build")
REVMESH = os.path.join(BINARY, "reference", "revmesh")
SQUARE = (np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float), np.array([[0, 1, 2], [0, 2, 3]]))


def test_a_valid_square():
    r = revmesh.check(*SQUARE)
    assert r["valid"] and r["exit_code"] == 0 and r["violations"] == []
    assert (r["dimension"], r["vertices"], r["elements"]) == (2, 4, 2)
    assert r["orientation"]["world"] == {"positive": 2, "negative": 0, "degenerate": 0}


def test_an_inverted_element_is_named_by_its_row():
    points, cells = revmesh.generate("grid", 2, 3)
    cells = cells.copy()
    cells[7] = cells[7][[1, 0, 2]]
    r = revmesh.check(points, cells)
    assert not r["valid"] and r["exit_code"] == 1
    first = r["violations"][0]
    assert (first["invariant"], first["kind"], first["elements"]) == ("I2", "inverted_world", [7])
    assert first["message"].startswith("element 7 (vertices")


def test_rest_checks_material_space_too():
    points, cells = SQUARE
    rest = points.copy()
    rest[2] = [-1, -1]  # element 0 folds in material space only
    r = revmesh.check(points, cells, rest)
    kinds = [v["kind"] for v in r["violations"]]
    assert "inverted_material" in kinds and "material" in r["orientation"]
    assert revmesh.check(points, cells)["valid"]


def test_2d_points_with_a_zero_third_column():
    points, cells = SQUARE
    xyz = np.column_stack([points, np.zeros(4)])
    assert revmesh.check(xyz, cells)["valid"]
    xyz[1, 2] = 1e-300
    with pytest.raises(ValueError, match="third coordinate must be exactly 0"):
        revmesh.check(xyz, cells)


@pytest.mark.parametrize(
    "cells,message",
    [
        (np.array([[1, 2, 3], [1, 3, 4]]), "0-based: are these cells 1-based"),
        (np.array([[0, 1, 2.0]]), "must hold integers"),
        (np.array([[0, 1]]), "m x 3"),
        (np.array([[0, 1, -1]]), "out of range"),
    ],
)
def test_arrays_that_are_not_a_mesh(cells, message):
    with pytest.raises(ValueError, match=message):
        revmesh.check(SQUARE[0], cells)


def test_not_finite_points():
    points = SQUARE[0].copy()
    points[3, 0] = np.nan
    with pytest.raises(ValueError, match=r"points\[3\] is not finite"):
        revmesh.check(points, SQUARE[1])


def test_the_same_report_as_the_command_line(tmp_path):
    # A gmsh-like file with lines before the triangles: the command names the triangles
    # by their tags; check() on the arrays by rows. Everything else is the same.
    points, cells = revmesh.generate("snapped", 2, 12, seed=4)
    cells = cells.copy()
    cells[3] = cells[3][[0, 2, 1]]
    path = str(tmp_path / "m.vtu")
    meshio.write(path, meshio.Mesh(np.column_stack([points, np.zeros(len(points))]), [("triangle", cells)]))
    cli = subprocess.run([REVMESH, "check", "--json", path], capture_output=True, text=True)
    assert cli.returncode == 1
    from_cli = json.loads(cli.stdout)
    ours = revmesh.check(points, cells)
    assert from_cli.pop("file") == path and ours.pop("file") == "<arrays>"
    assert from_cli == ours


def test_check_mesh_takes_meshio_meshes_and_their_material(tmp_path):
    points, cells = revmesh.generate("delaunay", 3, 10, seed=2)
    m = meshio.Mesh(points, [("triangle", np.array([[0, 1, 2]])), ("tetra", cells)])
    assert revmesh.check_mesh(m)["valid"]
    m.point_data["material"] = points * 2
    r = revmesh.check_mesh(m)
    assert r["valid"] and "material" in r["orientation"]
    m.point_data["material"] = points * np.array([1, 1, -1])  # mirrored: all inverted
    r = revmesh.check_mesh(m)
    assert r["orientation"]["material"]["negative"] == len(cells)
    with pytest.raises(ValueError, match="no 'tetra' or 'triangle'"):
        revmesh.check_mesh(meshio.Mesh(points, [("line", np.array([[0, 1]]))]))


def test_read_mesh_names_cells_as_the_file_does(tmp_path):
    source = os.environ.get("REVMESH_SOURCE_DIR", ".")
    d = revmesh.read_mesh(os.path.join(source, "fuzz", "corpus", "msh", "gmsh_box_bin41.msh"))
    assert d["points"].shape[1] == 3 and d["cells"].shape[1] == 4 and d["rest"] is None
    assert d["cell_names"][0] > 1  # gmsh tags, after the lines and triangles it skipped
    with pytest.raises(ValueError, match="cannot open"):
        revmesh.read_mesh(tmp_path / "missing.msh")
