arbiter_benchmark(simulation_bench
  SOURCES simulation_bench.cpp
  LIBRARIES arbiter::simulation)
