#!/usr/bin/env bash
# End-to-end benchmark of `revmesh check` on a ~1M-tetrahedron gmsh mesh of the unit cube.
#   scripts/bench_check.sh [REVMESH] [DATA_DIR]
# REVMESH defaults to build/reference/revmesh; DATA_DIR (the cached mesh, never in git) to
# build-bench-data/. H (mesh size, default 0.0165 -> ~1.0M tets), FORMAT (msh41 | msh22) and
# RUNS (default 3) come from the environment. Reports wall time and peak RSS of each run
# (/usr/bin/time -v), bytes of peak RSS per tetrahedron, and the machine. `revmesh check`
# prints no internal timings, so only end-to-end figures are reported.
# Targets: < 10 s wall, < 300 bytes per tetrahedron.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
REVMESH=$(realpath "${1:-$ROOT/build/reference/revmesh}")
DATA=${2:-$ROOT/build-bench-data}
H=${H:-0.0165}
FORMAT=${FORMAT:-msh41}
RUNS=${RUNS:-3}
[ -x /usr/bin/time ] || { echo "bench_check: /usr/bin/time missing (apt-get install time)" >&2; exit 2; }
mkdir -p "$DATA"
MESH=$DATA/cube_h${H}_$FORMAT.msh

if [ ! -s "$MESH" ]; then
  echo "generating $MESH with gmsh (h = $H) ..."
  cat >"$DATA/cube.geo" <<'EOF'
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
EOF
  /usr/bin/time -f "gmsh: %e s, %M KB peak" gmsh -3 -clmax "$H" -format "$FORMAT" \
    "$DATA/cube.geo" -o "$MESH.tmp" >"$DATA/gmsh.log" 2>&1 ||
    { tail -5 "$DATA/gmsh.log" >&2; exit 1; }
  tail -1 "$DATA/gmsh.log"
  mv "$MESH.tmp" "$MESH"
fi

echo "machine: $(nproc) cores, $(lscpu | grep 'Model name' | sed 's/Model name: *//')"
echo "mesh: $MESH ($(du -h "$MESH" | cut -f1))"
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
for run in $(seq "$RUNS"); do
  rc=0
  /usr/bin/time -v "$REVMESH" check --json "$MESH" >"$OUT/report.json" 2>"$OUT/time.txt" || rc=$?
  [ "$rc" -le 1 ] || { cat "$OUT/time.txt" >&2; exit 1; }
  /usr/bin/python3 - "$OUT/report.json" "$OUT/time.txt" "$run" "$rc" <<'PYEOF'
import json, re, sys
report, timing, run, rc = sys.argv[1], open(sys.argv[2]).read(), sys.argv[3], sys.argv[4]
r = json.load(open(report))
wall = re.search(r"Elapsed \(wall clock\) time.*: (?:(\d+):)?(\d+):([\d.]+)", timing)
seconds = int(wall[1] or 0) * 3600 + int(wall[2]) * 60 + float(wall[3])
user = float(re.search(r"User time \(seconds\): ([\d.]+)", timing)[1])
sys_ = float(re.search(r"System time \(seconds\): ([\d.]+)", timing)[1])
rss_kb = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", timing)[1])
n = r["elements"]
o = r["orientation"]["world"]
print(f"run {run}: exit {rc}, {r['vertices']} vertices, {n} tetrahedra "
      f"(+{o['positive']}/-{o['negative']}/0:{o['degenerate']}, valid {r['valid']}); "
      f"wall {seconds:.2f} s (user {user:.2f}, sys {sys_:.2f}), peak RSS {rss_kb / 1024:.1f} MiB "
      f"= {rss_kb * 1024 / n:.0f} bytes/tet, {n / seconds / 1e6:.2f} M tets/s end to end")
PYEOF
done
