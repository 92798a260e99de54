# The paper's graphs built from scripted behaviors, shared by the demo, tests and benchmarks.
add_library(arbiter_examples INTERFACE)
add_library(arbiter::examples ALIAS arbiter_examples)
target_include_directories(arbiter_examples INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(arbiter_examples INTERFACE arbiter::arbitration)

# The pictures of docs/behaviors.md and docs/emergency.md, drawn from the real behaviors on the
# shared maps: build/bin/behavior_pictures docs/pictures
if(TARGET arbiter_behaviors)
  add_executable(behavior_pictures behavior_pictures.cpp)
  target_link_libraries(behavior_pictures PRIVATE arbiter::behaviors)
  target_compile_definitions(behavior_pictures PRIVATE ARBITER_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  arbiter_warnings(behavior_pictures)
endif()
