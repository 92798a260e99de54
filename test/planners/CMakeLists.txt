arbiter_test(planners_tests
  SOURCES corridor_planner_test.cpp
  LIBRARIES arbiter::planners)
