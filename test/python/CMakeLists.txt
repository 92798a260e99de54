# The pytest suite of the Python bindings (docs/python.md). It runs the module from the build tree
# (build/python) with Debian's python3; without pytest it skips with a message (scripts/test
# installs python3-pytest).
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest" RESULT_VARIABLE have_pytest OUTPUT_QUIET ERROR_QUIET)
if(have_pytest EQUAL 0)
  add_test(NAME python.pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${ARBITER_PYTHON_DIR};ARBITER_SOURCE_DIR=${PROJECT_SOURCE_DIR};ARBITER_SHARED_DATA_DIR=${PROJECT_SOURCE_DIR}/../shared/data;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 900)
else()
  add_test(NAME python.pytest COMMAND ${CMAKE_COMMAND} -E echo "python3-pytest is not installed: the Python tests are skipped")
  set_tests_properties(python.pytest PROPERTIES SKIP_REGULAR_EXPRESSION "are skipped")
endif()

# `cmake --install` puts the package where Debian's python3 finds it (as test/downstream checks
# find_package for the C++ libraries).
add_test(NAME python.install
  COMMAND ${CMAKE_COMMAND}
    -DARBITER_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-work
    -DPREFIX=${CMAKE_INSTALL_PREFIX}
    -DPYTHON_DIR=${ARBITER_PYTHON_INSTALL_DIR}
    -DPYTHON=${Python3_EXECUTABLE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_install.cmake)
set_tests_properties(python.install PROPERTIES TIMEOUT 300)
