#!/usr/bin/env bash
# Issue 3's acceptance run, end to end on a gmsh-made rectangle: for stretch 1.5 and
# compress 0.66, with all or only boundary vertices driven, `revmesh run ... --verify full
# --undo` must exit 0; every `remeshed` row of stats.csv must have 0 inverted; final.vtu
# must be valid to the independent checker in world space AND in material space, with
# exactly the input's area in material space; restored.vtu must equal the input
# bit-for-bit; compress with the boundary driven must lower the element count.
#   run_gmsh_rect.sh REVMESH WORKDIR
set -uo pipefail
revmesh=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
checker=$here/../../scripts/independent_check.py
mkdir -p "$work"
cd "$work"
gmsh -2 -clmax 0.1 -format msh41 "$here/rect.geo" -o rect.msh >gmsh.log 2>&1 || { echo "gmsh failed"; exit 1; }

passed=0
failed=0
verdict() {  # verdict NAME STATUS MESSAGE
  if [ "$2" -eq 0 ]; then passed=$((passed + 1)); echo "ok    $1"; else failed=$((failed + 1)); echo "FAIL  $1: $3"; fi
}

for deform in "stretch 1.5" "compress 0.66"; do
  for move in boundary all; do
    set -- $deform
    name="$1-$move"
    out=out-$name
    "$revmesh" run --mesh rect.msh --deform "$1" --amount "$2" --steps 100 --metric quality \
      --threshold 0.5 --verify full --undo --move "$move" --frames none --quiet --out "$out"
    rc=$?
    verdict "$name: exit code" $rc "revmesh run exited $rc"
    [ $rc -eq 0 ] || continue
    /usr/bin/python3 - "$out" rect.msh "$checker" "$1" "$move" <<'PY'
import sys, csv, subprocess, fractions, meshio, numpy as np
out, rest, checker, deform, move = sys.argv[1:]
problems = []
for row in csv.DictReader(open(f"{out}/stats.csv")):
    if row["phase"] == "remeshed" and row["inverted"] != "0":
        problems.append(f"step {row['step']} ended with {row['inverted']} inverted")
final = meshio.read(f"{out}/final.vtu")
inp = meshio.read(rest)
tri = final.cells_dict["triangle"]
mat = final.point_data["material"]
# The material positions as a mesh of their own, for the independent checker.
meshio.write(f"{out}/material.vtu", meshio.Mesh(mat, [("triangle", tri)]), binary=True)
for f in (f"{out}/final.vtu", f"{out}/material.vtu"):
    r = subprocess.run(["/usr/bin/python3", checker, f], capture_output=True, text=True)
    if r.returncode != 0:
        problems.append(f"independent checker rejects {f}: {r.stdout.strip()[:300]}")
def area(points, cells):
    s = fractions.Fraction(0)
    for a, b, c in cells:
        ax, ay = map(fractions.Fraction, points[a][:2]); bx, by = map(fractions.Fraction, points[b][:2])
        cx, cy = map(fractions.Fraction, points[c][:2])
        s += ((bx - ax) * (cy - ay) - (by - ay) * (cx - ax)) / 2
    return s
a_in = area(inp.points, inp.cells_dict["triangle"])
a_mat = area(mat, tri)
if a_in != a_mat:
    problems.append(f"material area {a_mat} != input area {a_in}")
back = meshio.read(f"{out}/restored.vtu")
if not (np.array_equal(back.points[:, :2].view(np.uint64), inp.points[:, :2].view(np.uint64))
        and np.array_equal(back.cells_dict["triangle"], inp.cells_dict["triangle"])):
    problems.append("restored.vtu differs from the input")
# With only the boundary driven (the thesis set-up) the squeezed elements must go; a
# uniform compression of every vertex leaves no element below q_min = 0.5.
if deform == "compress" and move == "boundary" and len(tri) >= len(inp.cells_dict["triangle"]):
    problems.append(f"compress kept {len(tri)} of {len(inp.cells_dict['triangle'])} elements")
print("; ".join(problems) if problems else f"{len(inp.cells_dict['triangle'])} -> {len(tri)} triangles")
sys.exit(1 if problems else 0)
PY
    rc=$?
    verdict "$name: outputs" $rc "see above"
  done
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
