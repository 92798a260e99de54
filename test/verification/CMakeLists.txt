# Verification: graph files, lint, SMT proof, replay, SMT-LIB cross-check (z3 and cvc5 CLIs),
# and the conformance property of the encoding to the kernel (RapidCheck).
arbiter_test(verification_tests SOURCES format_test.cpp lint_test.cpp smt_test.cpp shadow_test.cpp
  LIBRARIES arbiter::verification arbiter::examples)

# A command line with only the verification subcommands, so the CLI tests do not depend on the
# other modules' subcommands (build/bin/arbiter has them all).
add_executable(arbiter_verification_cli ${PROJECT_SOURCE_DIR}/tools/src/main.cpp
  ${PROJECT_SOURCE_DIR}/tools/src/verify_command.cpp ${PROJECT_SOURCE_DIR}/tools/src/export_command.cpp
  ${PROJECT_SOURCE_DIR}/tools/src/replay_command.cpp ${PROJECT_SOURCE_DIR}/tools/src/lint_command.cpp)
target_include_directories(arbiter_verification_cli PRIVATE ${PROJECT_SOURCE_DIR}/tools/include)
target_link_libraries(arbiter_verification_cli PRIVATE arbiter::verification arbiter::examples)
target_compile_definitions(arbiter_verification_cli PRIVATE ARBITER_HAVE_VERIFICATION=1 ARBITER_VERSION="${PROJECT_VERSION}")
set_target_properties(arbiter_verification_cli PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/test-bin)
arbiter_warnings(arbiter_verification_cli)
arbiter_test(verification_cli_tests SOURCES cli_test.cpp LIBRARIES arbiter::verification)
add_dependencies(verification_cli_tests arbiter_verification_cli)
target_compile_definitions(verification_cli_tests PRIVATE
  ARBITER_VERIFICATION_CLI="$<TARGET_FILE:arbiter_verification_cli>")

# Conformance properties (RapidCheck, with the properties module's generators), run by ctest
# with a fixed seed and case count.
function(verification_rc_test name source rc_params)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE arbiter::verification arbiter::properties
    rapidcheck_gtest rapidcheck GTest::gtest GTest::gtest_main)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/test-bin)
  arbiter_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "RC_PARAMS=${rc_params}" LABELS properties)
endfunction()

if(TARGET arbiter_properties)
  find_package(rapidcheck CONFIG REQUIRED)
  set(ARBITER_CONFORMANCE_RC_PARAMS "seed=4242 max_success=120" CACHE STRING
    "RC_PARAMS of the conformance property run by ctest")
  verification_rc_test(verification_conformance_tests conformance_test.cpp "${ARBITER_CONFORMANCE_RC_PARAMS}")
  verification_rc_test(verification_screening_tests screening_test.cpp "seed=31337 max_success=150")
  verification_rc_test(verification_shadow_property_tests shadow_property_test.cpp "seed=1515 max_success=400")
endif()

# SPIN: the Promela model of the paper's and broken graphs, trails replayed in the kernel, and
# (with properties/) the conformance of SPIN simulations to the kernel.
arbiter_test(verification_spin_tests SOURCES spin_test.cpp LIBRARIES arbiter::verification arbiter::examples)
if(TARGET arbiter_properties)
  verification_rc_test(verification_spin_conformance_tests spin_conformance_test.cpp "seed=2026 max_success=60")
  verification_rc_test(verification_engines_tests engines_test.cpp "seed=7 max_success=10")
endif()
