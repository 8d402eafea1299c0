#!/usr/bin/env bash
# Installs every Debian package revmesh needs to build, test and plot. Idempotent.
set -euo pipefail
packages=(
  build-essential cmake pkg-config clang libclang-rt-14-dev
  libcgal-dev libgmp-dev libeigen3-dev zlib1g-dev
  libcli11-dev nlohmann-json3-dev libsimdjson-dev nettle-dev libpugixml-dev
  libgtest-dev libgmock-dev librapidcheck-dev libbenchmark-dev
  gmsh tetgen python3-meshio python3-matplotlib python3-numpy time parallel
  pybind11-dev python3-dev python3-pytest python3-hypothesis
)
packages+=(chromium)  # the trace viewer's browser tests (tests/viewer)
packages+=(doxygen)   # the API docs and their test api_docs (docs/Doxyfile, docs/api.md)
# A single-node Slurm for the test of scripts/slurm-plan.sh (label slurm), on request only.
[ "${1:-}" = "--slurm" ] && packages+=(slurm-wlm munge)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# The trace viewer (viewer/, docs/viewer.md) is built with Node.js >= 18 and npm; the build
# runs `npm ci` itself. Debian's nodejs, unless a node is already there; Debian's npm only
# if no npm came with it (a nodejs from elsewhere may bundle its own, which Debian's
# npm package would conflict with).
command -v node >/dev/null 2>&1 || missing+=(nodejs)
command -v npm >/dev/null 2>&1 || missing+=(npm)
if [ ${#missing[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y --no-install-recommends "${missing[@]}"
fi
