arbiter_test(planners_tests
  SOURCES corridor_planner_test.cpp stop_profiles_test.cpp evasive_test.cpp
          geometry_adapter_test.cpp failure_hook_test.cpp
  LIBRARIES arbiter::planners)
