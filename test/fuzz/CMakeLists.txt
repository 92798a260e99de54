# Fuzz harnesses of the readers (docs/reliability.md). The harness functions (harness.hpp) are
# built twice:
#  - in the normal build, fuzz_replay_test replays the stored regressions and the seed corpus
#    through them on every scripts/test;
#  - with -DARBITER_FUZZ=ON (scripts/fuzz: clang, -fsanitize=fuzzer-no-link,address,undefined on
#    everything), one libFuzzer executable per harness, fuzz_<harness>.
option(ARBITER_FUZZ "Build the libFuzzer executables of test/fuzz (clang only)" OFF)

set(ARBITER_FUZZ_VERIFICATION graphJson replayFile traceJsonl)
set(ARBITER_FUZZ_GEOMETRY osmReader lanelet2Loader commonroadLoader)
set(ARBITER_FUZZ_SIMULATION driveTrace)

if(ARBITER_FUZZ)
  set(harnesses ${ARBITER_FUZZ_VERIFICATION} ${ARBITER_FUZZ_GEOMETRY})
  if(TARGET arbiter_simulation)
    list(APPEND harnesses ${ARBITER_FUZZ_SIMULATION})
  endif()
  foreach(harness IN LISTS harnesses)
    add_executable(fuzz_${harness} libfuzzer_main.cpp seeds.cpp verification_harnesses.cpp)
    target_link_libraries(fuzz_${harness} PRIVATE arbiter::verification)
    if(harness IN_LIST ARBITER_FUZZ_GEOMETRY)
      target_sources(fuzz_${harness} PRIVATE geometry_harnesses.cpp)
      target_link_libraries(fuzz_${harness} PRIVATE arbiter::geometry)
    endif()
    if(harness IN_LIST ARBITER_FUZZ_SIMULATION)
      target_sources(fuzz_${harness} PRIVATE simulation_harnesses.cpp)
      target_link_libraries(fuzz_${harness} PRIVATE arbiter::simulation)
      target_compile_definitions(fuzz_${harness} PRIVATE ARBITER_FUZZ_HAVE_SIMULATION=1)
    endif()
    target_compile_definitions(fuzz_${harness} PRIVATE ARBITER_FUZZ_HARNESS=${harness}
      ARBITER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      ARBITER_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
    target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${harness} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz-bin)
  endforeach()
elseif(TARGET arbiter_verification AND TARGET arbiter_geometry)  # not in builds that skip them (scripts/mutation-test)
  if(TARGET arbiter_simulation)
    arbiter_test(fuzz_replay_test
      SOURCES replay_test.cpp verification_harnesses.cpp geometry_harnesses.cpp simulation_harnesses.cpp seeds.cpp
      LIBRARIES arbiter::verification arbiter::geometry arbiter::simulation)
    target_compile_definitions(fuzz_replay_test PRIVATE ARBITER_FUZZ_HAVE_SIMULATION=1)
  else()
    arbiter_test(fuzz_replay_test
      SOURCES replay_test.cpp verification_harnesses.cpp geometry_harnesses.cpp seeds.cpp
      LIBRARIES arbiter::verification arbiter::geometry)
  endif()
endif()
