arbiter_test(arbitration_tests
  SOURCES conditions_test.cpp schemes_test.cpp random_test.cpp lifecycle_test.cpp paper_graphs_test.cpp
  LIBRARIES arbiter::arbitration arbiter::examples)

# Own executable: it replaces the global allocation functions to count them.
arbiter_test(arbitration_allocation_tests
  SOURCES allocation_test.cpp ${PROJECT_SOURCE_DIR}/bench/arbitration/alloc_counter.cpp
  LIBRARIES arbiter::arbitration arbiter::examples)
target_include_directories(arbitration_allocation_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench/arbitration)

# The tests and docs/semantics.md name the same rules.
add_test(NAME arbitration.rule_coverage
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_rule_coverage.cmake)
