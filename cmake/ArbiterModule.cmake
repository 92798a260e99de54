# Helpers shared by every module's CMakeLists.txt.

# arbiter_warnings(<target>): the project's warning set, as errors unless switched off.
function(arbiter_warnings target)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    return()
  endif()
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast)
  if(ARBITER_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# arbiter_module(<name> [INTERFACE] [INSTALL] SOURCES ...): library target arbiter_<name>, alias
# arbiter::<name>, public headers in <name>/include. With INSTALL it is installed and exported
# as arbiter::<name> for find_package(arbiter); a module that links pkg-config targets must add
# their lookup to cmake/arbiterConfig.cmake.in before it may be installed.
function(arbiter_module name)
  cmake_parse_arguments(ARG "INTERFACE;INSTALL" "" "SOURCES" ${ARGN})
  set(target arbiter_${name})
  if(ARG_INTERFACE)
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  else()
    add_library(${target} STATIC ${ARG_SOURCES})
    set(scope PUBLIC)
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    arbiter_warnings(${target})
  endif()
  add_library(arbiter::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  target_compile_features(${target} ${scope} cxx_std_20)
  target_include_directories(${target} ${scope}
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  if(ARG_INSTALL)
    install(TARGETS ${target} EXPORT arbiterTargets
      ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
      LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endfunction()

# arbiter_test(<name> SOURCES ... LIBRARIES ...): a GoogleTest executable registered with ctest.
function(arbiter_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    ARBITER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ARBITER_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/test-bin)
  arbiter_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()
