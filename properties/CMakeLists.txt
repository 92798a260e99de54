# RapidCheck generators and the kernel's invariants as executable properties (DESIGN.md), used
# by test/properties/ and by `arbiter properties`. librapidcheck.a is not position-independent:
# link this static library into executables only, never into a shared library.
find_package(rapidcheck CONFIG REQUIRED)
arbiter_module(properties SOURCES
  src/generators.cpp
  src/reference.cpp
  src/harness.cpp
  src/checks.cpp
  src/properties.cpp
  src/stateful.cpp
  src/runner.cpp
  src/fallback_search.cpp)
target_link_libraries(arbiter_properties PUBLIC arbiter::arbitration rapidcheck PRIVATE arbiter::examples)
