# Installs arbiter into a temporary prefix and builds a tiny downstream project against it with
# find_package(arbiter), as a user would.
add_test(NAME downstream.find_package
  COMMAND ${CMAKE_COMMAND}
    -DARBITER_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/project
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_downstream.cmake)
set_tests_properties(downstream.find_package PROPERTIES TIMEOUT 300)
