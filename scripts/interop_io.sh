#!/usr/bin/env bash
# Interop check of the revmesh mesh-file I/O against third-party tools.
#   scripts/interop_io.sh IO_TOOL [WORKDIR]
# IO_TOOL is the io_tool test helper (tests/tools/io_tool.cpp). The script
#  1. writes meshes with revmesh (every format/encoding, 2D and 3D) and loads them with meshio
#     (/usr/bin/python3), comparing counts, coordinates (bit for bit), cells and material;
#  2. runs `gmsh -check` on the written .msh files and fails on any "Error" line;
#  3. reads gmsh-generated .msh 2.2/4.1 files and TetGen output with revmesh and compares
#     them with what meshio reads from the same files.
# Exit 0 on success; a missing tool (gmsh, tetgen, meshio) is a failure, not a skip.
set -euo pipefail
TOOL=$(realpath "$1")
WORK=${2:-$(mktemp -d)}
mkdir -p "$WORK"
cd "$WORK"
PY=/usr/bin/python3
fail() { echo "interop_io: FAIL: $*" >&2; exit 1; }
command -v gmsh >/dev/null || fail "gmsh not installed"
command -v tetgen >/dev/null || fail "tetgen not installed"
$PY -c 'import meshio' 2>/dev/null || fail "python3-meshio not installed"

# compare FILE: revmesh's dump of FILE against meshio's reading of FILE.
compare() {
  local f=$1
  "$TOOL" dump "$f" > "$f.dump" || fail "revmesh cannot read $f"
  $PY - "$f" "$f.dump" <<'PYEOF' || fail "meshio disagrees on $1"
import struct, sys, warnings
warnings.filterwarnings("ignore")
import meshio
import numpy as np
path, dump = sys.argv[1], sys.argv[2]
lines = open(dump).read().split("\n")
dim, nv, nc, has_mat = map(int, lines[0].split())
ours = [[float(x) for x in l.split()] for l in lines[1:1 + nv]]
cells = [[int(x) for x in l.split()] for l in lines[1 + nv:1 + nv + nc]]
m = meshio.read(path)
kind = "tetra" if dim == 3 else "triangle"
theirs = np.concatenate([c.data for c in m.cells if c.type == kind]) if any(
    c.type == kind for c in m.cells) else np.zeros((0, dim + 1), dtype=int)
def bits(x):
    return struct.pack("<d", float(x))
assert len(m.points) == nv, f"{path}: {len(m.points)} points in meshio, {nv} in revmesh"
assert len(theirs) == nc, f"{path}: {len(theirs)} cells in meshio, {nc} in revmesh"
for i in range(nv):
    for k in range(dim):
        assert bits(m.points[i][k]) == bits(ours[i][k]), f"{path}: vertex {i} coord {k}: {m.points[i][k]!r} vs {ours[i][k]!r}"
    if dim == 2 and m.points.shape[1] == 3:
        assert m.points[i][2] == 0.0
for c in range(nc):
    assert list(map(int, theirs[c])) == cells[c], f"{path}: cell {c}: {list(theirs[c])} vs {cells[c]}"
print(f"ok {path}: dim {dim}, {nv} vertices, {nc} cells")
PYEOF
}

# 1. revmesh writes, meshio reads.
for d in 2 3; do
  for enc in ascii base64 base64_zlib; do
    "$TOOL" sample $d s$d-$enc.vtu $enc
    "$TOOL" grid $d 4 g$d-$enc.vtu $enc
  done
  for v in msh22 msh41; do
    "$TOOL" sample $d s$d-$v.msh $v
    "$TOOL" grid $d 4 g$d-$v.msh $v
  done
  "$TOOL" sample $d s$d.mesh
  "$TOOL" grid $d 4 g$d.mesh
done
for f in s*.vtu g*.vtu s*.msh g*.msh s*.mesh g*.mesh; do compare "$f"; done

# material point data must reach meshio bit for bit too
$PY - s3-base64_zlib.vtu s2-ascii.vtu s3-msh41.msh <<'PYEOF' || fail "material data differs"
import sys, warnings
warnings.filterwarnings("ignore")
import meshio, numpy as np
for p in sys.argv[1:]:
    m = meshio.read(p)
    mat = m.point_data["material"]
    assert mat.shape == (len(m.points), 3), mat.shape
    assert np.array_equal(mat.view(np.uint64), (m.points * 0.5).view(np.uint64)), p
    print("ok material", p)
PYEOF

# 2. gmsh accepts the written .msh files (valid meshes only: gmsh checks geometry too).
for f in g*.msh; do
  out=$(gmsh -check "$f" 2>&1) || fail "gmsh -check $f exited non-zero"
  if grep -q "Error" <<<"$out"; then echo "$out" | grep Error >&2; fail "gmsh -check $f"; fi
  echo "ok gmsh -check $f"
done

# 3. gmsh- and tetgen-generated files, read by revmesh, compared with meshio.
cat > rect.geo <<'GEO'
SetFactory("OpenCASCADE");
Rectangle(1) = {0, 0, 0, 1, 0.5};
Mesh.MeshSizeMax = 0.1;
GEO
cat > box.geo <<'GEO'
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Mesh.MeshSizeMax = 0.25;
GEO
for v in msh22 msh41; do
  gmsh -2 -format $v rect.geo -o rect-$v.msh >/dev/null
  gmsh -3 -format $v box.geo -o box-$v.msh >/dev/null
  compare rect-$v.msh
  compare box-$v.msh
  # round trip through revmesh and back through gmsh
  "$TOOL" convert box-$v.msh box-$v-rt.vtu
  compare box-$v-rt.vtu
done
cat > box.poly <<'POLY'
8 3 0 0
1 0 0 0
2 1 0 0
3 1 1 0
4 0 1 0
5 0 0 1
6 1 0 1
7 1 1 1
8 0 1 1
6 1
1
4 1 2 3 4
1
4 5 6 7 8
1
4 1 2 6 5
1
4 2 3 7 6
1
4 3 4 8 7
1
4 4 1 5 8
0
0
POLY
tetgen -pqa0.01 box.poly >/dev/null
compare box.1.ele
tetgen -pqa0.02zo2 box.poly >/dev/null   # 0-based, 10-node tets
"$TOOL" dump box.1.node > box.1.dump || fail "revmesh cannot read tetgen -zo2 output"
# meshio cannot read 10-node tets: check the counts against the TetGen headers instead
read -r nv _ < <(grep -v '^#' box.1.node | head -n 1)
read -r nc _ < <(grep -v '^#' box.1.ele | head -n 1)
grep -q "^3 $nv $nc 0\$" box.1.dump || fail "tetgen -zo2: expected $nv vertices, $nc cells"
echo "interop_io: all checks passed"
