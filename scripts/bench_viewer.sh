#!/usr/bin/env bash
# How fast the trace viewer opens and steps on a 100k-tetrahedron bar with a 10,000-line
# trace, in headless Chromium (docs/performance.md, "Trace viewer").
#   scripts/bench_viewer.sh [REVMESH] [DATA_DIR]
# REVMESH defaults to build/reference/revmesh, DATA_DIR (never in git) to
# build-bench-data/viewer. The bar is `revmesh generate box --h 0.055` (106,920 tets);
# the trace is the first 10,000 lines of revmesh's own run twisting it by 18 degrees in
# 2 steps (a real trace: deform lines and every 3D operation; it is cached). RUNS
# (default 3) and STEPS (lines stepped, default 300) come from the environment.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
REVMESH=$(realpath "${1:-$ROOT/build/reference/revmesh}")
DATA=${2:-$ROOT/build-bench-data/viewer}
MODULES=$ROOT/build/viewer/npm
mkdir -p "$DATA"
cd "$DATA"
[ -s bar.vtu ] || "$REVMESH" generate box --h 0.055 -o bar.vtu
if [ ! -s t10k.jsonl ]; then
  echo "running the 2-step twist of the bar (a few minutes) ..."
  # Exit 4 (inverted world elements left after a step) is expected with the surface driven.
  "$REVMESH" run --mesh bar.vtu --steps 2 --amount 18 --frames none --quiet \
    --trace twist.jsonl --out run || [ $? -eq 4 ]
  head -n 10000 twist.jsonl >t10k.jsonl
fi
/usr/bin/time -f "revmesh view: %e s wall, %M KB peak" \
  "$REVMESH" view --mesh bar.vtu --trace t10k.jsonl -o view.html
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "chromium: $(/usr/bin/chromium --version 2>/dev/null)"
node "$ROOT/scripts/viewer_perf.mjs" --page view.html --modules "$MODULES" \
  --runs "${RUNS:-3}" --steps "${STEPS:-300}"
