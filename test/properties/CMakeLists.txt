# The property suite of the kernel (docs/properties.md). RapidCheck reads RC_PARAMS: a fixed
# seed and a modest case count keep `scripts/test` short; scripts/properties-long runs 100x.
find_package(rapidcheck CONFIG REQUIRED)
# (a plain variable, not a cache entry: a changed count must reach existing build trees)
set(ARBITER_PROPERTIES_RC_PARAMS "seed=12345 max_success=1000")
add_executable(properties_tests generators_test.cpp kernel_properties_test.cpp examples_test.cpp
  runner_test.cpp)
target_link_libraries(properties_tests PRIVATE arbiter::properties rapidcheck_gtest rapidcheck
  GTest::gtest GTest::gtest_main)
set_target_properties(properties_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/test-bin)
arbiter_warnings(properties_tests)
gtest_discover_tests(properties_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "RC_PARAMS=${ARBITER_PROPERTIES_RC_PARAMS}" LABELS properties)

# With the verification module: the runner on graph files read by its reader.
if(TARGET arbiter_verification)
  add_executable(properties_graph_file_tests graph_file_test.cpp)
  target_link_libraries(properties_graph_file_tests PRIVATE arbiter::properties arbiter::verification rapidcheck
    GTest::gtest GTest::gtest_main)
  set_target_properties(properties_graph_file_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/test-bin)
  arbiter_warnings(properties_graph_file_tests)
  gtest_discover_tests(properties_graph_file_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS properties)
endif()
