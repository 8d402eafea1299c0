#!/usr/bin/env bash
# Sets up, builds and runs the test suite.
#   scripts/test.sh             default suite (unit, property, interop), release build
#   scripts/test.sh --sanitize  the same suite under AddressSanitizer + UBSan
#   scripts/test.sh --fuzz      also the long property campaigns (label `slow`)
#   scripts/test.sh --slurm     only the Slurm test (label `slurm`: installs slurm-wlm and
#                               munge, starts a single-node Slurm; as root)
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-}"
if [ "$mode" = "--slurm" ]; then scripts/setup.sh --slurm; else scripts/setup.sh; fi
if [ "$mode" = "--sanitize" ]; then
  dir=$(scripts/build.sh --sanitize | tail -n 1)
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
else
  dir=$(scripts/build.sh | tail -n 1)
fi
exclude=(-LE "slow|slurm")
[ "$mode" = "--fuzz" ] && exclude=(-LE slurm)
[ "$mode" = "--slurm" ] && exclude=(-L slurm)
ctest --test-dir "$dir" --no-tests=error --output-on-failure -j "$(nproc)" "${exclude[@]}"
