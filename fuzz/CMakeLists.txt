# RapidCheck properties live here; libFuzzer harnesses are built with REVMESH_LIBFUZZER.
#
# Mesh-reader fuzzing. read_mesh_check.hpp holds the check (read, consistency, round trip
# through every writer); fuzz_read_mesh.cpp is the libFuzzer entry point, built once per
# format; fuzz_regressions.cpp replays fuzz/regressions/ and fuzz/corpus/ in every test run.
# Campaigns: scripts/fuzz.sh (docs/fuzz-campaign.md).

# Always built with the project's compiler: saved crashes stay regression tests.
add_executable(fuzz_regressions fuzz_regressions.cpp)
target_link_libraries(fuzz_regressions PRIVATE revmesh_core)
add_test(NAME fuzz_regressions
  COMMAND fuzz_regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set_tests_properties(fuzz_regressions PROPERTIES LABELS unit TIMEOUT 120)

if(REVMESH_LIBFUZZER)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "REVMESH_LIBFUZZER needs clang (configure with CXX=clang++)")
  endif()
  set(REVMESH_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  # The readers and writers themselves, instrumented for coverage (no GMP/CGAL needed).
  add_library(revmesh_fuzz_io OBJECT
    ${PROJECT_SOURCE_DIR}/reference/io/io.cpp ${PROJECT_SOURCE_DIR}/reference/io/io_vtu.cpp
    ${PROJECT_SOURCE_DIR}/reference/io/io_vtk.cpp
    ${PROJECT_SOURCE_DIR}/reference/io/io_msh.cpp ${PROJECT_SOURCE_DIR}/reference/io/io_medit.cpp
    ${PROJECT_SOURCE_DIR}/reference/io/io_tetgen.cpp)
  target_include_directories(revmesh_fuzz_io PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_options(revmesh_fuzz_io PUBLIC -fsanitize=fuzzer-no-link ${REVMESH_FUZZ_FLAGS})
  # pugixml (the .vtu XML) is Debian's build, not instrumented: coverage guides the reader only.
  find_package(pugixml 1.11 REQUIRED)
  target_link_libraries(revmesh_fuzz_io PUBLIC ZLIB::ZLIB pugixml::pugixml)
  # fuzz_read_vtu, fuzz_read_vtk, fuzz_read_msh, fuzz_read_medit, fuzz_read_tetgen.
  foreach(format vtu vtk msh medit tetgen)
    add_executable(fuzz_read_${format} fuzz_read_mesh.cpp)
    target_compile_definitions(fuzz_read_${format} PRIVATE REVMESH_FUZZ_FORMAT="${format}")
    target_link_libraries(fuzz_read_${format} PRIVATE revmesh_fuzz_io)
    target_link_options(fuzz_read_${format} PRIVATE -fsanitize=fuzzer ${REVMESH_FUZZ_FLAGS})
  endforeach()
  add_custom_target(fuzz_harnesses DEPENDS fuzz_read_vtu fuzz_read_vtk fuzz_read_msh
    fuzz_read_medit fuzz_read_tetgen)
endif()

# Trace reader and replay: the same idea (trace_check.hpp), with its own runner.
add_executable(fuzz_trace_regressions trace_regressions.cpp)
target_link_libraries(fuzz_trace_regressions PRIVATE revmesh_remesh)
add_test(NAME fuzz_trace_regressions
  COMMAND fuzz_trace_regressions ${CMAKE_CURRENT_SOURCE_DIR}/corpus/trace
    ${CMAKE_CURRENT_SOURCE_DIR}/regressions/trace)
set_tests_properties(fuzz_trace_regressions PROPERTIES LABELS unit TIMEOUT 120)
if(REVMESH_LIBFUZZER)
  # The whole library stack is instrumented (see the top-level CMakeLists.txt).
  add_executable(fuzz_trace fuzz_trace.cpp)
  target_link_libraries(fuzz_trace PRIVATE revmesh_remesh)
  target_link_options(fuzz_trace PRIVATE -fsanitize=fuzzer ${REVMESH_FUZZ_FLAGS})
  add_dependencies(fuzz_harnesses fuzz_trace)
endif()
