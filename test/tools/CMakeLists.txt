# Command-line tests: exit codes and output of build/bin/arbiter.
#   arbiter_cli_test(<name> EXIT <code> [OUTPUT <regex>] [ERROR <regex>] ARGS <arg>...)
function(arbiter_cli_test name)
  cmake_parse_arguments(ARG "" "EXIT;OUTPUT;ERROR" "ARGS" ${ARGN})
  # Arguments travel '|'-separated: a ';' would split the -D definition itself.
  list(JOIN ARG_ARGS "|" joined)
  set(defs "-DCOMMAND=$<TARGET_FILE:arbiter>|${joined}" -DEXPECT_EXIT=${ARG_EXIT})
  if(DEFINED ARG_OUTPUT)
    list(APPEND defs "-DEXPECT_OUTPUT=${ARG_OUTPUT}")
  endif()
  if(DEFINED ARG_ERROR)
    list(APPEND defs "-DEXPECT_ERROR=${ARG_ERROR}")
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
