# The `arbiter` command line (build/bin/arbiter). Every tools/src/*.cpp is part of it; each
# subcommand registers itself (see tools/include/arbiter/tools/subcommand.hpp), so adding a
# subcommand means adding one file.
file(GLOB ARBITER_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_executable(arbiter ${ARBITER_TOOL_SOURCES})
target_include_directories(arbiter PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${PROJECT_SOURCE_DIR}/examples/include)
foreach(module IN LISTS ARBITER_MODULES)
  if(TARGET arbiter_${module})
    target_link_libraries(arbiter PRIVATE arbiter::${module})
    string(TOUPPER ${module} upper)
    target_compile_definitions(arbiter PRIVATE ARBITER_HAVE_${upper}=1)
  endif()
endforeach()
target_compile_definitions(arbiter PRIVATE ARBITER_VERSION="${PROJECT_VERSION}")
arbiter_warnings(arbiter)
install(TARGETS arbiter RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Subcommands that print JSON (map info, reports) use nlohmann-json directly.
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(arbiter PRIVATE nlohmann_json::nlohmann_json)

# The page of `arbiter view` (tools/view: node + esbuild; docs/viewer.md).
add_subdirectory(view)
