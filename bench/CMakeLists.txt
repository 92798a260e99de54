find_package(benchmark REQUIRED)

# arbiter_benchmark(<name> SOURCES ... LIBRARIES ...): a Google Benchmark executable in bin/.
function(arbiter_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES} benchmark::benchmark)
  arbiter_warnings(${name})
endfunction()

foreach(module IN LISTS ARBITER_MODULES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
