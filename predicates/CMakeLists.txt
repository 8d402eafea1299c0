# The only place CGAL headers are included (keeps builds fast on 2 cores).
add_library(revmesh_predicates predicates.cpp exact_measure.cpp chebyshev.cpp chebyshev_exact.cpp)
target_include_directories(revmesh_predicates PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/revmesh>)
target_link_libraries(revmesh_predicates PRIVATE CGAL::CGAL PkgConfig::GMP)
set_target_properties(revmesh_predicates PROPERTIES POSITION_INDEPENDENT_CODE ON)
