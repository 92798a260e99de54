# Command-line tests: exit codes and output of build/bin/arbiter.
#   arbiter_cli_test(<name> EXIT <code> [OUTPUT <regex>] [ERROR <regex>] ARGS <arg>...)
function(arbiter_cli_test name)
  cmake_parse_arguments(ARG "" "EXIT;OUTPUT;ERROR;FILE;CONTENT" "ARGS" ${ARGN})
  # Arguments travel '|'-separated: a ';' would split the -D definition itself.
  list(JOIN ARG_ARGS "|" joined)
  set(defs "-DCOMMAND=$<TARGET_FILE:arbiter>|${joined}" -DEXPECT_EXIT=${ARG_EXIT})
  if(DEFINED ARG_OUTPUT)
    list(APPEND defs "-DEXPECT_OUTPUT=${ARG_OUTPUT}")
  endif()
  if(DEFINED ARG_ERROR)
    list(APPEND defs "-DEXPECT_ERROR=${ARG_ERROR}")
  endif()
  if(DEFINED ARG_FILE)  # a file the command writes, whose text must match CONTENT
    list(APPEND defs "-DEXPECT_FILE=${ARG_FILE}" "-DEXPECT_CONTENT=${ARG_CONTENT}")
  endif()
  add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND} ${defs} -P ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/expect.cmake)
endfunction()

arbiter_cli_test(no_arguments EXIT 2 ERROR "usage: arbiter <command>")
arbiter_cli_test(help EXIT 0 OUTPUT "demo +run the paper's experiment graph" ARGS --help)
arbiter_cli_test(unknown_command EXIT 2 ERROR "unknown command 'frobnicate'" ARGS frobnicate)
arbiter_cli_test(demo EXIT 0
  OUTPUT "decision: ChangeLaneRight.*decision: ParkNearGoal.*decision: SafeStop.*37 ticks; every tick handed out"
  ARGS demo)
arbiter_cli_test(demo_bad_option EXIT 2 ERROR "unknown option '--bogus'" ARGS demo --bogus)

if(TARGET arbiter_verification)
  set(graphs ${PROJECT_SOURCE_DIR}/examples/graphs)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/verify-out)
  arbiter_cli_test(export_promela EXIT 0 OUTPUT "ltl I3_commitment_respected.*ltl I5_scheme_order"
    ARGS export --format promela --example experiment)
  arbiter_cli_test(verify_spin_broken EXIT 1
    OUTPUT "I1_never_no_decision +VIOLATED.*replay.json.*verification FAILED"
    ARGS verify --engine spin --out ${out} ${graphs}/broken-no-safestop.json)
  # A relative --out (the SPIN work folder is then relative too), and a trail through a random
  # arbitrator whose replay must show the violation.
  arbiter_cli_test(verify_spin_relative_out EXIT 1
    OUTPUT "I2_fallback_when_all_else_fails +VIOLATED[^\n]*spin-relative-out/[^\n]*replay.json"
    ARGS verify --engine spin --out spin-relative-out ${graphs}/broken-safestop-drawn.json)
  arbiter_cli_test(verify_all_agree EXIT 0 OUTPUT "I3 +holds +holds +agree.*all invariants hold"
    ARGS verify --engine all --out ${out} ${graphs}/paper-experiment.json)
  arbiter_cli_test(verify_spin_compositional EXIT 0
    OUTPUT "compositional \\(one model per arbitrator\\).*UrbanDriving +I3_commitment_respected +holds.*all invariants hold"
    ARGS verify --engine spin --out ${out} ${graphs}/paper-automated-driving.json)
  arbiter_cli_test(export_svg EXIT 0 OUTPUT "<svg.*UrbanDriving" ARGS export --format svg --example experiment)
  # The safety report: every layer, a claims table, the counterexamples replayed by the kernel.
  set(report ${CMAKE_CURRENT_BINARY_DIR}/report-out)
  arbiter_cli_test(report_paper_experiment EXIT 0
    OUTPUT "I3  holds  commitment respected.*every claim holds; report: [^\n]*paper-experiment.report.md"
    FILE ${report}/paper-experiment.report.md
    CONTENT "\\*\\*I5\\*\\* scheme order \\| I5 holds[^|]*\\| holds \\([0-9]+ propert.*Every claim holds.*\\| SafeStop \\| alwaysInvocable, trusted, noThrow \\|"
    ARGS report --runs 20 --out ${report} ${graphs}/paper-experiment.json)
  arbiter_cli_test(report_broken EXIT 1 OUTPUT "I2  FAILS  the fallback.*NOT every claim holds"
    FILE ${report}/broken-safestop-drawn.report.md
    CONTENT "Nodes drawn in red.*I2 \\*\\*VIOLATED\\*\\*.*not run \\(--no-spin\\).*broken-safestop-drawn.I2.replay.json`. the kernel shows the violation.*L001 error"
    ARGS report --no-spin --runs 20 --out ${report} ${graphs}/broken-safestop-drawn.json)
  arbiter_cli_test(report_bad_runs EXIT 2 ERROR "--runs needs a count from 1 to 1000000, not 'many'"
    ARGS report --runs many ${graphs}/paper-experiment.json)
  arbiter_cli_test(verify_unknown_engine EXIT 2 ERROR "unknown engine 'nusmv'" ARGS verify --engine nusmv ${graphs}/paper-experiment.json)
endif()

# The graphs built from the real driving behaviors: exported as they describe themselves, equal to
# the example graph files, and proven.
if(TARGET arbiter_behaviors AND TARGET arbiter_verification)
  arbiter_cli_test(export_driving_graph_experiment EXIT 0 OUTPUT "\"name\": \"ChangeLaneRight\""
    ARGS export --format json --graph experiment)
  arbiter_cli_test(export_driving_graph_unknown EXIT 2 ERROR "unknown --graph 'highway'"
    ARGS export --format json --graph highway)
  add_test(NAME cli.export_driving_graph_full_verifies
    COMMAND sh -c "$<TARGET_FILE:arbiter> export --format json --graph full -o ${CMAKE_CURRENT_BINARY_DIR}/driving-full.json && cmp ${CMAKE_CURRENT_BINARY_DIR}/driving-full.json ${PROJECT_SOURCE_DIR}/examples/graphs/paper-automated-driving.json && $<TARGET_FILE:arbiter> verify ${CMAKE_CURRENT_BINARY_DIR}/driving-full.json | grep -q 'all invariants hold'")
endif()
