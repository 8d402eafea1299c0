# RapidCheck properties (label `property`: fixed seed, a few hundred cases each in the
# default run; label `slow`: the long campaign behind scripts/test.sh --fuzz).

  add_executable(fuzz_properties ${CMAKE_CURRENT_LIST_DIR}/properties.cpp)
  target_link_libraries(fuzz_properties PRIVATE revmesh_remesh revmesh_generators GTest::gtest_main rapidcheck
    PkgConfig::GMP)
  target_include_directories(fuzz_properties PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(fuzz_properties PRIVATE REVMESH_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(REVMESH_PROPERTY_CASES 1000 CACHE STRING "RapidCheck cases per property in the default run")
  add_test(NAME properties COMMAND fuzz_properties)
  set_tests_properties(properties PROPERTIES LABELS property TIMEOUT 900
    ENVIRONMENT "RC_PARAMS=seed=20261213 max_success=${REVMESH_PROPERTY_CASES} verbose_progress=0")
  # The campaign (label `slow`, scripts/test.sh --fuzz): more than 10^6 cases in all, most of
  # them where the operations are (docs/testing.md has the figures of a run). One test per
  # property, so that each has its own count and they can run side by side. The seed is
  # RapidCheck's random one unless REVMESH_CAMPAIGN_SEED is set; the scale multiplies
  # every count.
  set(REVMESH_CAMPAIGN_SEED "" CACHE STRING "RapidCheck seed of the campaign (empty: random)")
  set(REVMESH_CAMPAIGN_SCALE 1 CACHE STRING "multiplies the case count of every campaign property")
  set(_seed "")
  if(NOT REVMESH_CAMPAIGN_SEED STREQUAL "")
    set(_seed "seed=${REVMESH_CAMPAIGN_SEED} ")
  endif()
  foreach(_p IN ITEMS
      "Operations.KeepInvariantsAndUndoToSnapshot:600000"
      "Operations.ImproveTheirRegionAndKeepMaterialPositive:100000"
      "Runs.FullUndoRestoresTheInput:50000"
      "Runs.SameSeedSameBytes:20000"
      "Runs.UndoToStepKGivesTheFrameOfStepK:10000"
      "Checker.ReportsEachMutation:100000"
      "Predicates.Orient2dAgreesWithRationalsAndIsAntisymmetric:100000"
      "Predicates.Orient3dAgreesWithRationalsAndIsAntisymmetric:100000")
    string(REPLACE ":" ";" _pair "${_p}")
    list(GET _pair 0 _name)
    list(GET _pair 1 _cases)
    math(EXPR _cases "${_cases} * ${REVMESH_CAMPAIGN_SCALE}")
    add_test(NAME campaign.${_name} COMMAND fuzz_properties --gtest_filter=${_name})
    set_tests_properties(campaign.${_name} PROPERTIES LABELS slow TIMEOUT 86400
      ENVIRONMENT "RC_PARAMS=${_seed}max_success=${_cases} verbose_progress=0")
  endforeach()
