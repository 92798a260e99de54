arbiter_test(arbitration_tests
  SOURCES conditions_test.cpp schemes_test.cpp lifecycle_test.cpp paper_graphs_test.cpp
  LIBRARIES arbiter::arbitration arbiter::examples)
