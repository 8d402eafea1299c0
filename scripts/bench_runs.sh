#!/usr/bin/env bash
# The run benchmark: builds revmesh and the CGAL peer (bench/cgal_peer.cpp) into
# build-bench/ (Release, -DREVMESH_BENCH_PEER=ON), then prints the tables of
# bench/bench_runs.py. Arguments go to bench_runs.py (e.g. --only ladder,peer).
# Meshes and run outputs go to build-bench-data/ (never in git).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DREVMESH_BENCH_PEER=ON -DBUILD_TESTING=OFF >/dev/null
cmake --build build-bench -j "$(nproc)" --target revmesh bench_cgal_peer >/dev/null
/usr/bin/python3 bench/bench_runs.py --revmesh build-bench/reference/revmesh \
  --peer build-bench/bench/bench_cgal_peer "$@"
