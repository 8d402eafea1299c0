#!/bin/sh
# Installs a revmesh build into a fresh temporary prefix, then configures, builds and
# runs the example consumer (docs/examples/consumer) against that prefix only.
# Usage: install_consumer.sh BUILD_DIR
set -eu
build=${1:?usage: install_consumer.sh BUILD_DIR}
src=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/revmesh-install.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log"
config=$(find "$tmp/prefix" -name revmeshConfig.cmake | head -n 1)
if [ -z "$config" ]; then
  echo "install_consumer: no revmeshConfig.cmake installed: is cmake/install.cmake" \
       "included by the top-level CMakeLists.txt?" >&2
  exit 1
fi
# A sanitizer build installs instrumented static libraries: the consumer needs the same
# runtime flags to link them.
sanitize=
if grep -q '^REVMESH_SANITIZE:BOOL=ON' "$build/CMakeCache.txt" 2>/dev/null; then
  sanitize=-fsanitize=address,undefined
fi
# Only the fresh prefix may provide revmesh: no package registries, no build tree.
cmake -S "$src/docs/examples/consumer" -B "$tmp/build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS="$sanitize" -DCMAKE_EXE_LINKER_FLAGS="$sanitize" \
  -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF \
  -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF > "$tmp/configure.log" ||
  { cat "$tmp/configure.log"; exit 1; }
found=$(sed -n 's/^revmesh_DIR:PATH=//p' "$tmp/build/CMakeCache.txt")
case "$found" in
  "$tmp/prefix"/*) ;;
  *) echo "install_consumer: revmesh found at '$found', not in the fresh prefix" >&2; exit 1 ;;
esac
cmake --build "$tmp/build" -j1 > "$tmp/build.log" 2>&1 || { cat "$tmp/build.log"; exit 1; }
"$tmp/build/revmesh_consumer" "$tmp/work"
# The installed command works too.
"$tmp/prefix/bin/revmesh" replay --mesh "$tmp/work/square.mesh" --trace "$tmp/work/flips.jsonl" --reverse
echo "install_consumer: ok"
