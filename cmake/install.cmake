# Installation: the four libraries, the revmesh command, the headers and a CMake package,
# so that other projects can `find_package(revmesh)` and link revmesh::revmesh_remesh
# (docs/examples/consumer; tested by tests/interop/install_consumer.sh).
#
# Included from the top-level CMakeLists.txt after the targets exist:
#   include(cmake/install.cmake)
#
# Headers keep their source paths under include/revmesh/ ("reference/mesh/mesh.hpp",
# "predicates/predicates.hpp", "invariants/checker.hpp"), which the targets' INSTALL_INTERFACE
# include directory include/revmesh makes work; the oracle API is <revmesh/oracle.hpp>.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(_revmesh_root "${CMAKE_CURRENT_LIST_DIR}/..")
set(REVMESH_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/revmesh")

install(TARGETS revmesh_predicates revmesh_core revmesh_invariants revmesh_remesh revmesh_generators
  EXPORT revmeshTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS revmesh RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The plot scripts of `revmesh experiment`, found relative to the binary (bin/../share).
list(TRANSFORM REVMESH_PLOT_SCRIPTS PREPEND "${_revmesh_root}/scripts/" OUTPUT_VARIABLE _plot_scripts)
install(FILES ${_plot_scripts} DESTINATION ${CMAKE_INSTALL_DATADIR}/revmesh/scripts)
foreach(_dir reference predicates invariants)
  install(DIRECTORY "${_revmesh_root}/${_dir}/" DESTINATION include/revmesh/${_dir}
    FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(FILES "${_revmesh_root}/include/revmesh/oracle.hpp"
  "${_revmesh_root}/include/revmesh/rapidcheck.hpp" DESTINATION include/revmesh)
install(EXPORT revmeshTargets NAMESPACE revmesh:: DESTINATION ${REVMESH_INSTALL_CMAKEDIR})

# Static libraries carry their PRIVATE dependencies into the link interface
# ($<LINK_ONLY:...>): CGAL and GMP (predicates), zlib and pugixml (mesh files), nlohmann_json,
# simdjson and Nettle (traces). The package must define those targets for its consumers too.
get_target_property(_revmesh_type revmesh_predicates TYPE)
if(_revmesh_type STREQUAL "STATIC_LIBRARY")
  set(REVMESH_STATIC ON)
else()
  set(REVMESH_STATIC OFF)
endif()
file(WRITE "${PROJECT_BINARY_DIR}/revmeshConfig.cmake.in" [=[
# revmesh CMake package: find_package(revmesh) defines revmesh::revmesh_predicates,
# revmesh::revmesh_core, revmesh::revmesh_invariants, revmesh::revmesh_remesh and
# revmesh::revmesh_generators (random valid meshes; <revmesh/rapidcheck.hpp> needs
# RapidCheck besides).
@PACKAGE_INIT@
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.3 NO_MODULE)
if(@REVMESH_STATIC@)
  find_dependency(ZLIB)
  find_dependency(pugixml 1.11)
  find_dependency(nlohmann_json 3)
  find_dependency(simdjson)
  find_dependency(CGAL)
  find_dependency(PkgConfig)
  if(NOT TARGET PkgConfig::GMP)
    pkg_check_modules(GMP REQUIRED IMPORTED_TARGET gmp gmpxx)
  endif()
  if(NOT TARGET PkgConfig::NETTLE)
    pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)
  endif()
endif()
include("${CMAKE_CURRENT_LIST_DIR}/revmeshTargets.cmake")
check_required_components(revmesh)
]=])
configure_package_config_file("${PROJECT_BINARY_DIR}/revmeshConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/revmeshConfig.cmake" INSTALL_DESTINATION ${REVMESH_INSTALL_CMAKEDIR})
write_basic_package_version_file("${PROJECT_BINARY_DIR}/revmeshConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/revmeshConfig.cmake"
  "${PROJECT_BINARY_DIR}/revmeshConfigVersion.cmake" DESTINATION ${REVMESH_INSTALL_CMAKEDIR})
