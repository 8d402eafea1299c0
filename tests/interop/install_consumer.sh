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
# The RapidCheck generators (docs/examples/consumer/property.cpp).
RC_PARAMS="seed=1 max_success=50 verbose_progress=0" "$tmp/build/revmesh_consumer_property"
# The installed Python module imports from the prefix alone and checks a mesh.
pydir=$(find "$tmp/prefix" -type d -name revmesh -path '*dist-packages*' | head -n 1)
[ -n "$pydir" ] || { echo "install_consumer: no Python package installed" >&2; exit 1; }
# REVMESH_PYTHON_ENV: in a sanitizer build, ASan's runtime preloaded (tests/CMakeLists.txt).
(cd "$tmp" && env ${REVMESH_PYTHON_ENV:-} PYTHONPATH=$(dirname "$pydir") /usr/bin/python3 -c "
import revmesh
assert revmesh.__file__.startswith('$tmp/prefix'), revmesh.__file__
p, c = revmesh.generate('sliver', 3, 5)
assert revmesh.check(p, c)['valid']
print('install_consumer: python ok')")
# The installed command works too.
"$tmp/prefix/bin/revmesh" replay --mesh "$tmp/work/square.mesh" --trace "$tmp/work/flips.jsonl" --reverse
# The installed command stands alone: `experiment` draws its figures with the plot scripts
# installed next to it (bin/../share/revmesh/scripts), not with the source tree's. A copy
# of the prefix whose plot script is a stub shows which script ran.
(cd "$tmp/work" && env -u REVMESH_SCRIPTS "$tmp/prefix/bin/revmesh" experiment 3d-reverse --out rev \
  >rev.txt 2>rev.err) || { cat "$tmp/work/rev.err" >&2; exit 1; }
[ -s "$tmp/work/rev/reverse.png" ] || { echo "install_consumer: experiment drew no figure" >&2; cat "$tmp/work/rev.err" >&2; exit 1; }
cp -a "$tmp/prefix" "$tmp/moved"
printf 'import sys\nopen(sys.argv[1] + "/stub-ran", "w").write("yes")\n' \
  >"$tmp/moved/share/revmesh/scripts/plot_experiment3d.py"
(cd "$tmp/work" && env -u REVMESH_SCRIPTS "$tmp/moved/bin/revmesh" experiment 3d-reverse --out rev2 \
  >rev2.txt 2>rev2.err) || { cat "$tmp/work/rev2.err" >&2; exit 1; }
[ -f "$tmp/work/rev2/stub-ran" ] || { echo "install_consumer: a moved prefix's revmesh did not use its own plot scripts" >&2; exit 1; }
echo "install_consumer: ok"
