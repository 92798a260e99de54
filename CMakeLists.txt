cmake_minimum_required(VERSION 3.25)
project(arbiter VERSION 0.1.0
  DESCRIPTION "Hierarchical behavior-based arbitration for automated driving, formally checked"
  LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

include(CTest)          # defines BUILD_TESTING (ON by default)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Off in a plain CMake build: a user's compiler may warn where ours does not. The project's own
# scripts (scripts/test, scripts/demo, CI) turn it on, and every build type is kept warning-free
# with GCC 12 (test/downstream builds Release with it on).
option(ARBITER_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(ARBITER_BUILD_BENCHMARKS "Build the Google Benchmark suites in bench/" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(ArbiterModule)

# Dependencies are found once, here, in the order PITFALLS.md asks for (Eigen3 before CGAL and
# FCL). Each module links only what it needs; heavy ones (CGAL) stay PRIVATE to their module.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)

# Modules, in dependency order (arrows of DESIGN.md). A module folder that does not exist yet
# is skipped, so the tree builds at every stage of the project.
# ARBITER_SKIP_MODULES leaves modules out (with everything that needs them), e.g. for a quick
# kernel-only build: -DARBITER_SKIP_MODULES="geometry;planners".
set(ARBITER_SKIP_MODULES "" CACHE STRING "Modules to leave out of the build (semicolon list)")
set(ARBITER_ALL_MODULES arbitration properties verification geometry planners behaviors simulation)
set(ARBITER_MODULES "")
foreach(module IN LISTS ARBITER_ALL_MODULES)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${module}/CMakeLists.txt AND NOT module IN_LIST ARBITER_SKIP_MODULES)
    list(APPEND ARBITER_MODULES ${module})
    add_subdirectory(${module})
  endif()
endforeach()

add_subdirectory(tools)
add_subdirectory(examples)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
if(ARBITER_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Package export: downstream projects call find_package(arbiter) and link arbiter::<module>.
install(EXPORT arbiterTargets
  NAMESPACE arbiter::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/arbiter)
export(EXPORT arbiterTargets NAMESPACE arbiter::
  FILE ${PROJECT_BINARY_DIR}/arbiterTargets.cmake)
configure_package_config_file(cmake/arbiterConfig.cmake.in
  ${PROJECT_BINARY_DIR}/arbiterConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/arbiter)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/arbiterConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/arbiterConfig.cmake ${PROJECT_BINARY_DIR}/arbiterConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/arbiter)
