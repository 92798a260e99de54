add_library(behaviors_test_support STATIC support.cpp)
target_link_libraries(behaviors_test_support PUBLIC arbiter::behaviors GTest::gtest)
target_compile_definitions(behaviors_test_support PRIVATE ARBITER_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
arbiter_warnings(behaviors_test_support)

arbiter_test(behaviors_tests
  SOURCES graphs_test.cpp lane_test.cpp costs_test.cpp parking_test.cpp
  LIBRARIES arbiter::behaviors arbiter::verification behaviors_test_support)
