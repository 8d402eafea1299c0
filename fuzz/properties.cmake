# RapidCheck properties (label `property`: fixed seed, a few hundred cases each in the
# default run; label `slow`: the long campaign behind scripts/test.sh --fuzz).

  add_executable(fuzz_properties ${CMAKE_CURRENT_LIST_DIR}/properties.cpp)
  target_link_libraries(fuzz_properties PRIVATE revmesh_remesh revmesh_generators GTest::gtest_main rapidcheck
    PkgConfig::GMP)
  target_include_directories(fuzz_properties PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(fuzz_properties PRIVATE REVMESH_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(REVMESH_PROPERTY_CASES 1000 CACHE STRING "RapidCheck cases per property in the default run")
  set(REVMESH_CAMPAIGN_CASES 100000 CACHE STRING "RapidCheck cases per property in the campaign")
  add_test(NAME properties COMMAND fuzz_properties)
  set_tests_properties(properties PROPERTIES LABELS property TIMEOUT 900
    ENVIRONMENT "RC_PARAMS=seed=20261213 max_success=${REVMESH_PROPERTY_CASES} verbose_progress=0")
  add_test(NAME properties_campaign COMMAND fuzz_properties)
  set_tests_properties(properties_campaign PROPERTIES LABELS slow TIMEOUT 86400
    ENVIRONMENT "RC_PARAMS=max_success=${REVMESH_CAMPAIGN_CASES}")

