#!/usr/bin/env bash
# Re-runs the thesis experiments of section 5.1 and copies their figures and printed
# facts into docs/figures/ (docs/experiments-2d.md quotes them).
set -euo pipefail
cd "$(dirname "$0")/.."
dir=$(scripts/build.sh | tail -n 1)
mkdir -p docs/figures out/experiments
for x in 2d-stretch 2d-compress 2d-threshold; do
  "$dir/reference/revmesh" experiment "$x" --out "out/experiments/$x" > "docs/figures/$x.txt"
  for f in out/experiments/$x/*.png; do cp "$f" "docs/figures/$x-$(basename "$f")"; done
done
ls docs/figures
