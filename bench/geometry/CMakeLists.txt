arbiter_benchmark(geometry_bench
  SOURCES geometry_bench.cpp
  LIBRARIES arbiter::geometry)
target_compile_definitions(geometry_bench PRIVATE
  ARBITER_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
