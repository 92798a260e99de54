add_library(behaviors_test_support STATIC support.cpp)
target_link_libraries(behaviors_test_support PUBLIC arbiter::behaviors GTest::gtest)
target_compile_definitions(behaviors_test_support PRIVATE ARBITER_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
arbiter_warnings(behaviors_test_support)

arbiter_test(behaviors_tests
  SOURCES graphs_test.cpp lane_test.cpp replan_test.cpp costs_test.cpp parking_test.cpp intersection_test.cpp merge_test.cpp harm_test.cpp emergency_test.cpp
  LIBRARIES arbiter::behaviors arbiter::verification behaviors_test_support)

# The contract properties on generated environments (RapidCheck; RC_PARAMS fixes the seed and a
# case count that keeps scripts/test short: every case plans with Ipopt and OMPL).
find_package(rapidcheck CONFIG REQUIRED)
set(ARBITER_BEHAVIORS_RC_PARAMS "seed=4711 max_success=60")
add_executable(behaviors_contract_tests contract_properties_test.cpp)
target_link_libraries(behaviors_contract_tests PRIVATE arbiter::behaviors behaviors_test_support rapidcheck_gtest
  rapidcheck GTest::gtest GTest::gtest_main)
target_compile_definitions(behaviors_contract_tests PRIVATE ARBITER_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
set_target_properties(behaviors_contract_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/test-bin)
arbiter_warnings(behaviors_contract_tests)
gtest_discover_tests(behaviors_contract_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "RC_PARAMS=${ARBITER_BEHAVIORS_RC_PARAMS}" LABELS properties)

# The per-behavior time budget (a decorator over any behavior; kernel only, fake clock).
arbiter_test(behaviors_time_budget_tests SOURCES time_budget_test.cpp LIBRARIES arbiter::arbitration)
target_include_directories(behaviors_time_budget_tests PRIVATE ${PROJECT_SOURCE_DIR}/behaviors/include)
