#!/usr/bin/env bash
# Re-runs the thesis experiments of chapter 5 and copies their figures and printed
# facts into docs/figures/ (docs/experiments-2d.md and docs/experiments-3d.md quote them).
#   make-doc-figures.sh [2d|3d|all]     (default all)
set -euo pipefail
cd "$(dirname "$0")/.."
which=${1:-all}
dir=$(scripts/build.sh | tail -n 1)
mkdir -p docs/figures out/experiments
names=()
[ "$which" = 3d ] || names+=(2d-stretch 2d-compress 2d-threshold)
[ "$which" = 2d ] || names+=(3d-twist-threshold 3d-twist-timesteps 3d-stretch-threshold 3d-control-mesh
  3d-twist-angles 3d-stretch-timesteps 3d-stretch-factors 3d-reverse 3d-pass-timings)
for x in "${names[@]}"; do
  "$dir/reference/revmesh" experiment "$x" --out "out/experiments/$x" > "docs/figures/$x.txt"
  for f in out/experiments/$x/*.png; do cp "$f" "docs/figures/$x-$(basename "$f")"; done
done
ls docs/figures
