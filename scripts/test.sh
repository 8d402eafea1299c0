#!/usr/bin/env bash
# Sets up, builds and runs the test suite.
#   scripts/test.sh             default suite (unit, property, interop), release build
#   scripts/test.sh --sanitize  the same suite under AddressSanitizer + UBSan
#   scripts/test.sh --fuzz      also the long property campaigns (label `slow`)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
mode="${1:-}"
if [ "$mode" = "--sanitize" ]; then
  dir=$(scripts/build.sh --sanitize | tail -n 1)
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
else
  dir=$(scripts/build.sh | tail -n 1)
fi
exclude=(-LE slow)
[ "$mode" = "--fuzz" ] && exclude=()
ctest --test-dir "$dir" --no-tests=error --output-on-failure -j "$(nproc)" "${exclude[@]}"
