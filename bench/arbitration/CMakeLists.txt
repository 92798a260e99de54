arbiter_benchmark(arbitration_bench SOURCES tick_bench.cpp alloc_counter.cpp LIBRARIES arbiter::arbitration arbiter::examples)

# Not a benchmark: a fixed tick count for callgrind (see the file's header).
add_executable(arbitration_tick_profile tick_profile.cpp)
target_link_libraries(arbitration_tick_profile PRIVATE arbiter::arbitration arbiter::examples)
arbiter_warnings(arbitration_tick_profile)
