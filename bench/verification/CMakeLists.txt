arbiter_benchmark(verification_spin_bench SOURCES spin_bench.cpp LIBRARIES arbiter::verification arbiter::examples)
