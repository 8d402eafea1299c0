add_executable(bench_predicates bench_predicates.cpp)
target_link_libraries(bench_predicates PRIVATE revmesh_predicates benchmark::benchmark)
# CGAL and GMP only for the comparison baselines (EPICK kernel objects, GMP rationals).
target_link_libraries(bench_predicates PRIVATE CGAL::CGAL PkgConfig::GMP)

add_executable(bench_checker bench_checker.cpp)
target_link_libraries(bench_checker PRIVATE revmesh_invariants benchmark::benchmark)

# The CGAL peer of bench/bench_runs.py (Tetrahedral_remeshing: heavy headers), only on request.
option(REVMESH_BENCH_PEER "Build bench_cgal_peer, CGAL's tetrahedral remeshing as a peer" OFF)
if(REVMESH_BENCH_PEER)
  add_executable(bench_cgal_peer cgal_peer.cpp)
  target_link_libraries(bench_cgal_peer PRIVATE CGAL::CGAL)
endif()
