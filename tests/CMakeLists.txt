include(GoogleTest)
# revmesh_test(NAME LABEL file...) : one gtest executable, its tests labelled LABEL.
function(revmesh_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE revmesh_remesh revmesh_invariants revmesh_core GTest::gtest_main
    rapidcheck PkgConfig::GMP)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    REVMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" REVMESH_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

revmesh_test(test_predicates unit predicates/test_predicates.cpp)
# The double Chebyshev LP against the exact one (a RapidCheck property, fixed seed).
add_executable(test_chebyshev predicates/test_chebyshev.cpp)
target_link_libraries(test_chebyshev PRIVATE revmesh_predicates GTest::gtest_main rapidcheck
  PkgConfig::GMP)
target_include_directories(test_chebyshev PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(test_chebyshev PROPERTIES LABELS property DISCOVERY_TIMEOUT 60
  ENVIRONMENT "RC_PARAMS=seed=20261216 max_success=20000 verbose_progress=0")
revmesh_test(test_io unit reference/io/test_io.cpp)
revmesh_test(test_mesh unit reference/mesh/test_mesh.cpp reference/mesh/test_quality.cpp
             reference/mesh/test_incidence.cpp)
revmesh_test(test_checker unit invariants/test_checker.cpp)
revmesh_test(test_ops2d unit reference/remesh/test_ops2d.cpp)
revmesh_test(test_ops3d unit reference/remesh/test_ops3d.cpp)
revmesh_test(test_run unit reference/run/test_run.cpp)
# The mesh generators and <revmesh/rapidcheck.hpp> (a RapidCheck property, fixed seed).
add_executable(test_generators reference/generate/test_generators.cpp)
target_link_libraries(test_generators PRIVATE revmesh_generators GTest::gtest_main rapidcheck)
target_include_directories(test_generators PRIVATE ${PROJECT_SOURCE_DIR}/include)
gtest_discover_tests(test_generators PROPERTIES LABELS property DISCOVERY_TIMEOUT 60
  ENVIRONMENT "RC_PARAMS=seed=20261216 max_success=300 verbose_progress=0")

# Mesh-file interop with meshio, gmsh and tetgen (scripts/interop_io.sh, helper tools/io_tool).
add_executable(revmesh_io_tool tools/io_tool.cpp)
target_link_libraries(revmesh_io_tool PRIVATE revmesh_core)
add_test(NAME interop_io
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/interop_io.sh $<TARGET_FILE:revmesh_io_tool>
    ${CMAKE_CURRENT_BINARY_DIR}/interop_io)
set_tests_properties(interop_io PROPERTIES LABELS interop TIMEOUT 300)

# revmesh check against an independent exact checker (scripts/independent_check.py).
add_test(NAME interop_check_agreement COMMAND ${PROJECT_SOURCE_DIR}/tests/interop/check_agreement.sh $<TARGET_FILE:revmesh> ${CMAKE_CURRENT_BINARY_DIR}/check_agreement)
set_tests_properties(interop_check_agreement PROPERTIES LABELS interop TIMEOUT 600)

# Trace replay (reference/replay.*), `revmesh replay` and the oracle API.
revmesh_test(test_replay unit reference/replay/test_replay.cpp)
add_dependencies(test_replay revmesh)  # the command-line tests run the revmesh binary

# The installed package: cmake --install into a fresh prefix, then build and run the
# example consumer (docs/examples/consumer) against that prefix only.
add_test(NAME interop_install_consumer
  COMMAND ${PROJECT_SOURCE_DIR}/tests/interop/install_consumer.sh ${PROJECT_BINARY_DIR})
set_tests_properties(interop_install_consumer PROPERTIES LABELS interop TIMEOUT 900)
if(REVMESH_PYTHON_ENV)  # sanitizer build: what python3 needs to load the module
  string(REPLACE ";" " " _env "${REVMESH_PYTHON_ENV}")
  set_tests_properties(interop_install_consumer PROPERTIES ENVIRONMENT "REVMESH_PYTHON_ENV=${_env}")
endif()
# SIGINT / SIGTERM: a run finishes its step, writes its outputs and exits 130.
add_test(NAME run_signals COMMAND ${PROJECT_SOURCE_DIR}/tests/reference/cli/run_signals.sh $<TARGET_FILE:revmesh>
  ${CMAKE_CURRENT_BINARY_DIR}/run_signals)
set_tests_properties(run_signals PROPERTIES LABELS unit TIMEOUT 120)
# The quick chapter-5 experiments end to end, --dirichlet-form thesis and --version.
add_test(NAME cli_experiments COMMAND ${PROJECT_SOURCE_DIR}/tests/reference/cli/experiments.sh $<TARGET_FILE:revmesh>
  ${CMAKE_CURRENT_BINARY_DIR}/cli_experiments)
set_tests_properties(cli_experiments PROPERTIES LABELS unit TIMEOUT 300)
# experiment --plan through GNU parallel -j2 and --collect: byte-identical to the serial runs.
add_test(NAME cli_plan_parallel COMMAND ${PROJECT_SOURCE_DIR}/tests/reference/cli/plan_parallel.sh
  $<TARGET_FILE:revmesh> ${CMAKE_CURRENT_BINARY_DIR}/cli_plan_parallel)
set_tests_properties(cli_plan_parallel PROPERTIES LABELS unit TIMEOUT 300)
# scripts/slurm-plan.sh on a single-node Slurm started by the test (root; scripts/test.sh
# --slurm installs slurm-wlm): label slurm, outside the default run.
add_test(NAME slurm_plan COMMAND ${PROJECT_SOURCE_DIR}/tests/reference/cli/slurm_plan.sh
  $<TARGET_FILE:revmesh> ${CMAKE_CURRENT_BINARY_DIR}/slurm_plan)
set_tests_properties(slurm_plan PROPERTIES LABELS slurm TIMEOUT 600)
add_test(NAME interop_run_gmsh_rect
  COMMAND ${PROJECT_SOURCE_DIR}/tests/interop/run_gmsh_rect.sh $<TARGET_FILE:revmesh>
    ${CMAKE_CURRENT_BINARY_DIR}/run_gmsh_rect)
set_tests_properties(interop_run_gmsh_rect PROPERTIES LABELS interop TIMEOUT 600)
add_test(NAME interop_run_gmsh_box
  COMMAND ${PROJECT_SOURCE_DIR}/tests/interop/run_gmsh_box.sh $<TARGET_FILE:revmesh>
    ${CMAKE_CURRENT_BINARY_DIR}/run_gmsh_box)
set_tests_properties(interop_run_gmsh_box PROPERTIES LABELS interop TIMEOUT 600)

# Differential use on real third-party output: gmsh / TetGen (/ Netgen) meshes, improved
# and refined across tools, judged by revmesh check and the independent checker.
add_test(NAME interop_differential COMMAND ${PROJECT_SOURCE_DIR}/tests/interop/differential.sh $<TARGET_FILE:revmesh> ${CMAKE_CURRENT_BINARY_DIR}/differential)
set_tests_properties(interop_differential PROPERTIES LABELS interop TIMEOUT 600)

# The trace viewer: its data and `revmesh view` (unit), and the page in headless Chromium
# driven by puppeteer-core (label browser, in the default run; tests/viewer/browser_test.mjs
# keeps each case's traces, page and screenshot.png under build/tests/viewer/CASE).
revmesh_test(test_view unit reference/cli/test_view.cpp ${PROJECT_SOURCE_DIR}/reference/cli/cmd_view.cpp)
target_link_libraries(test_view PRIVATE revmesh_viewer_page nlohmann_json::nlohmann_json)
add_dependencies(test_view revmesh)
if(REVMESH_VIEWER)
  find_program(REVMESH_CHROMIUM NAMES chromium chromium-browser
    DOC "Chromium for the viewer's browser tests (Debian: apt-get install chromium)")
  foreach(_case 2d 3d failure)
    add_test(NAME viewer_browser_${_case}
      COMMAND ${REVMESH_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer/browser_test.mjs
        --case ${_case} --revmesh $<TARGET_FILE:revmesh> --modules ${REVMESH_NPM_DIR}
        --chromium ${REVMESH_CHROMIUM} --work ${CMAKE_CURRENT_BINARY_DIR}/viewer)
    set_tests_properties(viewer_browser_${_case} PROPERTIES LABELS browser TIMEOUT 300)
  endforeach()
endif()
# The library's layers (docs/architecture.md): no layer uses one above it.
add_test(NAME layers COMMAND ${PROJECT_SOURCE_DIR}/tests/reference/layers.sh ${PROJECT_SOURCE_DIR}
  ${CMAKE_CURRENT_BINARY_DIR}/layers)
set_tests_properties(layers PROPERTIES LABELS unit TIMEOUT 60)
# The thesis experiments (docs/experiments-2d.md, docs/experiments-3d.md): each one prints
# what its docs/figures/NAME.txt says, times apart (every such file; about 25 s in all).
add_test(NAME docs_figures COMMAND ${PROJECT_SOURCE_DIR}/tests/docs_figures.sh $<TARGET_FILE:revmesh>
  ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/docs_figures)
set_tests_properties(docs_figures PROPERTIES LABELS unit TIMEOUT 600)
# The manual (docs/manual/): every chapter's example prints what the chapter says, and every
# operation figure's trace line still does what its caption says (scripts/draw_operations.py).
add_test(NAME manual_examples COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_manual.py
  $<TARGET_FILE:revmesh>)
set_tests_properties(manual_examples PROPERTIES LABELS unit TIMEOUT 300)
add_test(NAME manual_figures COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/draw_operations.py
  $<TARGET_FILE:revmesh> ${PROJECT_SOURCE_DIR}/docs/figures --check)
set_tests_properties(manual_figures PROPERTIES LABELS unit TIMEOUT 300)
# The API docs (docs/api.md): doxygen on the installed headers (docs/Doxyfile) gives no
# warning, so every public name is documented; and the check fails on an undocumented one.
find_program(DOXYGEN_EXECUTABLE doxygen
  DOC "Doxygen for the API docs and their test (Debian: apt-get install doxygen)")
add_test(NAME api_docs COMMAND ${PROJECT_SOURCE_DIR}/tests/api_docs.sh "${DOXYGEN_EXECUTABLE}"
  ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/api_docs)
set_tests_properties(api_docs PROPERTIES LABELS unit TIMEOUT 120)
