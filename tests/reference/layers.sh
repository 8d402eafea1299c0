#!/usr/bin/env bash
# scripts/check_layers.py: the repository keeps its layering, and the script catches a
# layer that uses one above it, or a file outside the layer folders.
# Usage: layers.sh SOURCE_DIR WORK_DIR
set -euo pipefail
src=$1 work=$2
py=/usr/bin/python3
"$py" "$src/scripts/check_layers.py" "$src"

rm -rf "$work" && mkdir -p "$work/t/reference/replay" "$work/t/reference/remesh"
echo '#pragma once' >"$work/t/reference/remesh/remesher.hpp"
printf '#include "reference/remesh/remesher.hpp"\n' >"$work/t/reference/replay/replay.cpp"
if "$py" "$src/scripts/check_layers.py" "$work/t" >"$work/out1"; then
  echo "FAIL: replay using the remesher was not reported"; exit 1
fi
grep -q 'reference/replay/replay.cpp:1: layer replay may not use layer remesh' "$work/out1"

rm "$work/t/reference/replay/replay.cpp"
echo '#pragma once' >"$work/t/reference/loose.hpp"
if "$py" "$src/scripts/check_layers.py" "$work/t" >"$work/out2"; then
  echo "FAIL: a file outside the layer folders was not reported"; exit 1
fi
grep -q 'reference/loose.hpp: in no layer' "$work/out2"
echo "layers test ok"
