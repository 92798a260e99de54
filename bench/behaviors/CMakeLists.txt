arbiter_benchmark(behaviors_bench
  SOURCES behaviors_bench.cpp
  LIBRARIES arbiter::behaviors)
target_compile_definitions(behaviors_bench PRIVATE
  ARBITER_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
