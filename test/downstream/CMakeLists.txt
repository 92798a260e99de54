# Installs arbiter into a temporary prefix and builds a tiny downstream project against it with
# find_package(arbiter), as a user would.
add_test(NAME downstream.find_package
  COMMAND ${CMAKE_COMMAND}
    -DARBITER_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/project
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_downstream.cmake)
set_tests_properties(downstream.find_package PROPERTIES TIMEOUT 300)

# A user's first build is a plain Release build: configure the sources as Release (with warnings
# as errors, to keep -O3 warning-free), build and install the libraries and the tool, and build
# the downstream project against that install.
add_test(NAME downstream.release_build
  COMMAND ${CMAKE_COMMAND}
    -DPROJECT_SOURCE=${PROJECT_SOURCE_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/project
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/release
    -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_release.cmake)
set_tests_properties(downstream.release_build PROPERTIES TIMEOUT 1500 RUN_SERIAL TRUE)
