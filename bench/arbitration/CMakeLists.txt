arbiter_benchmark(arbitration_bench SOURCES tick_bench.cpp alloc_counter.cpp LIBRARIES arbiter::arbitration arbiter::examples)
