#!/usr/bin/env bash
# Sets up, builds and runs the main job: `revmesh run` on its built-in default, writing
# frames, stats and a plot into out/main/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
dir=$(scripts/build.sh | tail -n 1)
mkdir -p out
"$dir/reference/revmesh" run --out out/main "$@"
/usr/bin/python3 scripts/plot_stats.py out/main/stats.csv out/main/worst.png
echo "wrote out/main (stats.csv, summary.json, run.pvd, final.vtu, worst.png)"
