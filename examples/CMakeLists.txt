# The paper's graphs built from scripted behaviors, shared by the demo, tests and benchmarks.
add_library(arbiter_examples INTERFACE)
add_library(arbiter::examples ALIAS arbiter_examples)
target_include_directories(arbiter_examples INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arbiter_examples INTERFACE arbiter::arbitration)
