# Core: mesh with two spaces, quality, mesh files, starting meshes. pugixml parses the XML of
# .vtu files (Debian's libpugixml-dev; its package config defines pugixml::pugixml).
find_package(pugixml 1.11 REQUIRED)
add_library(revmesh_core
  mesh/quality.cpp
  io/io.cpp io/io_vtu.cpp io/io_vtk.cpp io/io_msh.cpp io/io_medit.cpp io/io_tetgen.cpp
  generate/generate.cpp)
target_include_directories(revmesh_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/revmesh>)
target_link_libraries(revmesh_core PUBLIC revmesh_predicates Eigen3::Eigen PRIVATE ZLIB::ZLIB
  pugixml::pugixml)
set_target_properties(revmesh_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The revmesh command.
add_executable(revmesh cli/cli.cpp cli/cmd_check.cpp cli/cmd_generate.cpp cli/experiment.cpp
  cli/cmd_replay.cpp cli/cmd_view.cpp)
# `revmesh experiment` draws its figures with these scripts, found relative to the binary
# in ../share/revmesh/scripts: copied there for the build tree's binary (build/reference/revmesh
# -> build/share/revmesh/scripts), installed there by cmake/install.cmake.
set(REVMESH_PLOT_SCRIPTS plot_stats.py plot_experiment.py plot_experiment3d.py)
foreach(_script ${REVMESH_PLOT_SCRIPTS})
  configure_file(${PROJECT_SOURCE_DIR}/scripts/${_script}
    ${PROJECT_BINARY_DIR}/share/revmesh/scripts/${_script} COPYONLY)
endforeach()
set(REVMESH_PLOT_SCRIPTS ${REVMESH_PLOT_SCRIPTS} PARENT_SCOPE)  # for cmake/install.cmake
target_link_libraries(revmesh PRIVATE revmesh_core revmesh_invariants CLI11::CLI11
  nlohmann_json::nlohmann_json)

# revmesh_version() and revmesh_commit() (commands.hpp): generated at every build from the
# project version and the git commit (cmake/version_info.cmake), rewritten only on change.
set(revmesh_version_cpp ${CMAKE_CURRENT_BINARY_DIR}/version_info.cpp)
add_custom_target(revmesh_version_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${revmesh_version_cpp}
    -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/version_info.cmake
  BYPRODUCTS ${revmesh_version_cpp} VERBATIM)

# The remesher: journal-driven operations, passes, deformations, the run driver.
add_library(revmesh_remesh ${revmesh_version_cpp}
  remesh/remesher.cpp remesh/passes.cpp
  remesh/ops/op_flip.cpp remesh/ops/op_contract.cpp remesh/ops/op_insert.cpp
  remesh/ops/op_smooth.cpp remesh/ops/op_boundary_smooth.cpp
  remesh/ops/op3_flip.cpp remesh/ops/op3_flip22.cpp remesh/ops/op3_split.cpp
  remesh/ops/op3_face_removal.cpp remesh/ops/op3_contract.cpp remesh/ops/op3_insert.cpp
  replay/trace.cpp replay/replay.cpp replay/reports.cpp replay/oracle.cpp
  run/deform.cpp run/run.cpp run/print_error.cpp)
target_link_libraries(revmesh_remesh PUBLIC revmesh_invariants revmesh_core PRIVATE nlohmann_json::nlohmann_json
  simdjson::simdjson PkgConfig::NETTLE)
# include/revmesh/oracle.hpp, the oracle API, is included as <revmesh/oracle.hpp>.
target_include_directories(revmesh_remesh PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(revmesh_remesh PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_dependencies(revmesh_remesh revmesh_version_info)
target_link_libraries(revmesh PRIVATE revmesh_remesh)

# Random valid meshes for property tests (mesh_generators.hpp): the Python module's
# generate() and strategies, and the RapidCheck instances of <revmesh/rapidcheck.hpp>. Its
# own library because CGAL's triangulations are costly to compile.
add_library(revmesh_generators generate/mesh_generators.cpp generate/delaunay.cpp)
target_link_libraries(revmesh_generators PUBLIC revmesh_invariants revmesh_core PRIVATE CGAL::CGAL)
set_target_properties(revmesh_generators PROPERTIES POSITION_INDEPENDENT_CODE ON)
