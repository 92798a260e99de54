arbiter_benchmark(planners_bench
  SOURCES corridor_planner_bench.cpp
  LIBRARIES arbiter::planners)
