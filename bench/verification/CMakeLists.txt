arbiter_benchmark(verification_spin_bench SOURCES spin_bench.cpp LIBRARIES arbiter::verification arbiter::examples)
arbiter_benchmark(verification_smt_bench SOURCES smt_bench.cpp LIBRARIES arbiter::verification arbiter::examples)
arbiter_benchmark(verification_lint_bench SOURCES lint_bench.cpp LIBRARIES arbiter::verification)
