add_executable(bench_predicates bench_predicates.cpp)
target_link_libraries(bench_predicates PRIVATE revmesh_predicates benchmark::benchmark)
# CGAL and GMP only for the comparison baselines (EPICK kernel objects, GMP rationals).
target_link_libraries(bench_predicates PRIVATE CGAL::CGAL PkgConfig::GMP)

add_executable(bench_checker bench_checker.cpp)
target_link_libraries(bench_checker PRIVATE revmesh_invariants benchmark::benchmark)
