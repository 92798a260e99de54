# The property suite of the kernel (docs/properties.md). RapidCheck reads RC_PARAMS: a fixed
# seed and a modest case count keep `scripts/test` short; scripts/properties-long runs 100x.
find_package(rapidcheck CONFIG REQUIRED)
set(ARBITER_PROPERTIES_RC_PARAMS "seed=12345 max_success=1000" CACHE STRING
  "RC_PARAMS of the property tests run by ctest")
add_executable(properties_tests generators_test.cpp kernel_properties_test.cpp examples_test.cpp
  runner_test.cpp)
target_link_libraries(properties_tests PRIVATE arbiter::properties rapidcheck_gtest rapidcheck
  GTest::gtest GTest::gtest_main)
set_target_properties(properties_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/test-bin)
arbiter_warnings(properties_tests)
gtest_discover_tests(properties_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "RC_PARAMS=${ARBITER_PROPERTIES_RC_PARAMS}" LABELS properties)
