#!/usr/bin/env bash
# The 3D remesher end to end on a gmsh-made box (unstructured tets, unlike the built-in
# Kuhn grid): for the thesis's twist (180 degrees) and stretch (1.7), surface driven,
# `revmesh run ... --verify full --undo --trace` must exit 0 with no inverted tet after
# any remeshing step and operations actually applied; final.vtu must be valid to the
# independent checker in world space AND in material space, with exactly the input's
# volume in material space; restored.vtu must equal the input bit-for-bit; and the trace
# must replay cleanly, forwards and reversed. Across the two runs every 3D operation,
# boundary variants included, must be kept at least once.
#   run_gmsh_box.sh REVMESH WORKDIR
set -uo pipefail
revmesh=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
checker=$here/../../scripts/independent_check.py
mkdir -p "$work"
cd "$work"
gmsh -3 -clmax 0.2 -format msh41 "$here/box.geo" -o box.msh >gmsh.log 2>&1 || { echo "gmsh failed"; exit 1; }

passed=0
failed=0
verdict() {  # verdict NAME STATUS MESSAGE
  if [ "$2" -eq 0 ]; then passed=$((passed + 1)); echo "ok    $1"; else failed=$((failed + 1)); echo "FAIL  $1: $3"; fi
}

for deform in "twist 180" "stretch 1.7"; do
  set -- $deform
  name=$1
  out=out-$name
  "$revmesh" run --mesh box.msh --deform "$1" --amount "$2" --steps 100 --verify full --undo \
    --trace "$out.jsonl" --frames none --quiet --out "$out"
  rc=$?
  verdict "$name: exit code" $rc "revmesh run exited $rc"
  [ $rc -eq 0 ] || continue
  "$revmesh" replay --mesh box.msh --trace "$out.jsonl" --reverse >"$out.replay" 2>&1
  rc=$?
  verdict "$name: trace replays and reverses" $rc "$(tail -n 2 "$out.replay")"
  /usr/bin/python3 - "$out" box.msh "$checker" <<'PY'
import sys, csv, json, subprocess, meshio, numpy as np
out, rest, checker = sys.argv[1:]
problems = []
for row in csv.DictReader(open(f"{out}/stats.csv")):
    if row["phase"] == "remeshed" and row["inverted"] != "0":
        problems.append(f"step {row['step']} ended with {row['inverted']} inverted")
applied = json.load(open(f"{out}/summary.json"))["totals"]["ops_applied"]
if applied == 0:
    problems.append("no operation was applied: the test would prove nothing")
final = meshio.read(f"{out}/final.vtu")
inp = meshio.read(rest)
tets = final.cells_dict["tetra"]
mat = final.point_data["material"]
meshio.write(f"{out}/material.vtu", meshio.Mesh(mat, [("tetra", tets)]), binary=True)
for f in (f"{out}/final.vtu", f"{out}/material.vtu"):
    r = subprocess.run(["/usr/bin/python3", checker, f], capture_output=True, text=True)
    if r.returncode != 0:
        problems.append(f"independent checker rejects {f}: {r.stdout.strip()[:300]}")
def volume(f):
    r = subprocess.run(["/usr/bin/python3", checker, "--measure", f], capture_output=True, text=True)
    return r.stdout.strip()
v_in, v_mat = volume(rest), volume(f"{out}/material.vtu")
if v_in != v_mat or not v_in:
    problems.append(f"material volume {v_mat} != input volume {v_in}")
back = meshio.read(f"{out}/restored.vtu")
if not (np.array_equal(back.points.view(np.uint64), inp.points.view(np.uint64))
        and np.array_equal(back.cells_dict["tetra"], inp.cells_dict["tetra"])):
    problems.append("restored.vtu differs from the input")
print("; ".join(problems) if problems
      else f"{len(inp.cells_dict['tetra'])} -> {len(tets)} tets, {applied} operations")
sys.exit(1 if problems else 0)
PY
  rc=$?
  verdict "$name: outputs" $rc "see above"
done
# Every 3D operation of the thesis is used: across the two runs, each kind is kept at least
# once (summary.json counts the boundary variants apart) and its trace name appears.
/usr/bin/python3 - out-twist out-stretch <<'PY'
import sys, json, collections
kept, lines = collections.Counter(), collections.Counter()
for out in sys.argv[1:]:
    for op, c in json.load(open(f"{out}/summary.json"))["operations"].items():
        kept[op] += c["applied"]
    for line in open(f"{out}.jsonl"):
        lines[json.loads(line).get("op", "header")] += 1
want = ["flip23", "flip32", "edge_removal", "multi_face_removal", "contraction",
        "boundary_contraction", "insertion", "smoothing", "boundary_smoothing"]
missing = [op for op in want if kept[op] == 0]
missing += [f"trace op {op}" for op in want if "boundary" not in op and lines[op] == 0]
print("kept: " + ", ".join(f"{op} {kept[op]}" for op in want + ["flip22", "flip44"]))
if missing:
    print("never used: " + ", ".join(missing))
sys.exit(1 if missing else 0)
PY
verdict "every 3D operation kept at least once" $? "see above"
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
