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
arbiter_cli_test(version EXIT 0 OUTPUT "^arbiter [0-9]+[.][0-9]+[.][0-9]+" ARGS --version)
# A directory given as a map: exit 2, named (it used to be an internal error, exit 3).
arbiter_cli_test(map_directory EXIT 2 ERROR "examples: is a directory" ARGS map info ${PROJECT_SOURCE_DIR}/examples)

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
  arbiter_cli_test(verify_all_agree EXIT 0 OUTPUT "I3 +holds +holds +agree.*I1-I5 hold \\(I6"
    ARGS verify --engine all --out ${out} ${graphs}/paper-experiment.json)
  # SPIN alone does not check I2's "not shadowed": everything it checked holds, yet it must not
  # say "all invariants hold", and it exits 1.
  arbiter_cli_test(verify_spin_compositional EXIT 1
    OUTPUT "compositional \\(one model per arbitrator\\).*UrbanDriving +I3_commitment_respected +holds.*I2 not shadowed: not checked by SPIN.*NOT ESTABLISHED: every property SPIN checked holds"
    ARGS verify --engine spin --out ${out} ${graphs}/paper-automated-driving.json)
  arbiter_cli_test(export_svg EXIT 0 OUTPUT "<svg.*UrbanDriving" ARGS export --format svg --example experiment)
  # The safety report: every layer, a claims table, the counterexamples replayed by the kernel.
  set(report ${CMAKE_CURRENT_BINARY_DIR}/report-out)
  arbiter_cli_test(report_paper_experiment EXIT 0
    OUTPUT "I3  holds  commitment respected.*I6  tested \\(not proven\\)  lifecycle.*I1, I2, I3, I4, I5 hold; I6 is tested, not proven[^\n]*; report: [^\n]*paper-experiment.report.md"
    FILE ${report}/paper-experiment.report.md
    CONTENT "\\*\\*I5\\*\\* scheme order \\| I5 holds[^|]*\\| holds \\([0-9]+ propert.*\\*\\*I6\\*\\* lifecycle — \\*tested, not proven\\*.*I1, I2, I3, I4, I5 hold; I6 is tested, not proven.*\\| SafeStop \\| alwaysInvocable, trusted, noThrow \\|"
    ARGS report --runs 20 --out ${report} ${graphs}/paper-experiment.json)
  arbiter_cli_test(report_broken EXIT 1 OUTPUT "I2  FAILS  the fallback.*NOT every claim holds"
    FILE ${report}/broken-safestop-drawn.report.md
    CONTENT "Nodes drawn in red.*I2 \\*\\*VIOLATED\\*\\*.*not run \\(--no-spin\\).*broken-safestop-drawn.I2.replay.json`. the kernel shows the violation.*L001 error"
    ARGS report --no-spin --runs 20 --out ${report} ${graphs}/broken-safestop-drawn.json)
  # Closed-loop evidence in the report: a short drive of the experiment graph is listed, with its
  # structure recognized as this graph file's; a folder that is no drive's output is bad input.
  add_test(NAME cli.report_drive
    COMMAND sh -c "$<TARGET_FILE:arbiter> drive --graph experiment --time-limit 3 --out ${report}/drive >/dev/null && $<TARGET_FILE:arbiter> report --no-spin --runs 5 --drive ${report}/drive --out ${report}/with-drive ${graphs}/paper-experiment.json >/dev/null && grep -q '^## Closed-loop evidence' ${report}/with-drive/paper-experiment.report.md && grep -q '| experiment | yes | town |' ${report}/with-drive/paper-experiment.report.md && $<TARGET_FILE:arbiter> report --no-spin --runs 5 --drive ${report}/drive --out ${report}/other ${graphs}/paper-automated-driving.json >/dev/null; grep -q '| experiment | no: other nodes |' ${report}/other/paper-automated-driving.report.md")
  arbiter_cli_test(report_drive_missing EXIT 2 ERROR "--drive [^:]*nowhere: no summary.json in it"
    ARGS report --drive ${CMAKE_CURRENT_BINARY_DIR}/nowhere ${graphs}/paper-experiment.json)
  arbiter_cli_test(report_bad_runs EXIT 2 ERROR "--runs needs a count from 1 to 1000000, not 'many'"
    ARGS report --runs many ${graphs}/paper-experiment.json)
  # Progress of long runs: on a terminal one line on standard error, rewritten in place; nothing
  # when standard error is not a terminal.
  find_program(ARBITER_SCRIPT_PROGRAM script)
  if(ARBITER_SCRIPT_PROGRAM)
    add_test(NAME cli.verify_progress_on_a_terminal
      COMMAND ${ARBITER_SCRIPT_PROGRAM} -qec "$<TARGET_FILE:arbiter> verify ${graphs}/planted-400.json --out ${out}" /dev/null)
    set_tests_properties(cli.verify_progress_on_a_terminal PROPERTIES
      PASS_REGULAR_EXPRESSION "\rarbiter verify: [0-9]+ s: encoding[^\r]*\r.*verification FAILED")
  endif()
  arbiter_cli_test(verify_no_progress_off_a_terminal EXIT 1 ERROR "^$" OUTPUT "verification FAILED"
    ARGS verify --out ${out} ${graphs}/planted-400.json)
  # A replay file names its graph relative to itself, so both can be moved together.
  set(moved ${CMAKE_CURRENT_BINARY_DIR}/moved)
  add_test(NAME cli.replay_files_move_with_their_graph
    COMMAND sh -c "set -e; rm -rf ${moved} ${moved}.2; mkdir -p ${moved}/graphs; cp ${graphs}/broken-no-safestop.json ${moved}/graphs/; rc=0; $<TARGET_FILE:arbiter> verify --out ${moved}/cex ${moved}/graphs/broken-no-safestop.json > /dev/null || rc=$?; test $rc -eq 1; grep -q '\"graphFile\": \"../graphs/broken-no-safestop.json\"' ${moved}/cex/broken-no-safestop.I1.replay.json; mv ${moved} ${moved}.2; rc=0; $<TARGET_FILE:arbiter> replay ${moved}.2/cex/broken-no-safestop.I1.replay.json || rc=$?; test $rc -eq 1; echo replay-exit-1")
  set_tests_properties(cli.replay_files_move_with_their_graph PROPERTIES
    PASS_REGULAR_EXPRESSION "the kernel shows the violation of I1.*replay-exit-1")
  arbiter_cli_test(report_json EXIT 0
    OUTPUT "^{\n  \"graph\": \"[^\n]*paper-experiment.json\",.*\"claims\": .*\"id\": \"I3\",\n *\"title\": \"commitment respected\",\n *\"holds\": true,\n *\"status\": \"holds\".*\"id\": \"I6\",\n *\"title\": \"lifecycle\",\n *\"holds\": false,\n *\"status\": \"tested, not proven\".*\"every_claim_holds\": false,\n *\"no_claim_fails\": true,\n *\"tested_not_proven\": \\[\n *\"I6\"\n *\\].*\"report\": \"[^\n]*paper-experiment.report.md\""
    ARGS report --json --no-spin --runs 10 --out ${CMAKE_CURRENT_BINARY_DIR}/report-json ${graphs}/paper-experiment.json)
  arbiter_cli_test(report_help_explains_the_spin_modes EXIT 0
    OUTPUT "--compositional  SPIN checks one model per arbitrator.*--monolithic     SPIN checks one model of the whole graph"
    ARGS report --help)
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
    COMMAND sh -c "$<TARGET_FILE:arbiter> export --format json --graph full -o ${CMAKE_CURRENT_BINARY_DIR}/driving-full.json && cmp ${CMAKE_CURRENT_BINARY_DIR}/driving-full.json ${PROJECT_SOURCE_DIR}/examples/graphs/paper-automated-driving.json && $<TARGET_FILE:arbiter> verify ${CMAKE_CURRENT_BINARY_DIR}/driving-full.json | grep -q 'I1-I5 hold (I6'")
endif()

# arbiter plan: every numeric option is range-checked (exit 2, the range named), numbers are
# decimal, infeasible braking names the constraint, one unit per quantity, --json.
if(TARGET arbiter_planners)
  set(plan_svg ${CMAKE_CURRENT_BINARY_DIR}/plan-out.svg)
  arbiter_cli_test(plan_hexadecimal_radius EXIT 2 ERROR "--radius needs a decimal number \\(0 or from 55 to 100000 m\\), got '0x10'"
    ARGS plan --radius 0x10 -o ${plan_svg})
  arbiter_cli_test(plan_speed_out_of_range EXIT 2 ERROR "--speed must be from 0 to 144 km/h[^,]*, got 1e6"
    ARGS plan --speed 1e6 -o ${plan_svg})
  arbiter_cli_test(plan_huge_speed EXIT 2 ERROR "--speed must be from 0 to 144 km/h" ARGS plan --speed 1e9 -o ${plan_svg})
  arbiter_cli_test(plan_width_out_of_range EXIT 2 ERROR "--width must be from 0.5 to 20 m, got 1e308"
    ARGS plan --width 1e308 -o ${plan_svg})
  arbiter_cli_test(plan_self_crossing_road EXIT 2 ERROR "--radius must be 0 or from 55 to 100000 m \\(a smaller radius makes the road cross itself\\), got 30"
    ARGS plan --radius 30 -o ${plan_svg})
  arbiter_cli_test(plan_stop_behind_the_front EXIT 2 ERROR "--stop-at must be from 2.4 to 250 m \\(the ego's front is 2.4 m ahead of its centre\\), got 0.1"
    ARGS plan --stop-at 0.1 -o ${plan_svg})
  arbiter_cli_test(plan_offset_nan EXIT 2 ERROR "--offset needs a decimal number \\(from -1.75 to 1.75 m\\), got 'nan'"
    ARGS plan --offset nan -o ${plan_svg})
  arbiter_cli_test(plan_missing_value EXIT 2 ERROR "--limit needs a value" ARGS plan --limit)
  foreach(option radius speed limit leader-gap leader-speed stop-at offset width)
    arbiter_cli_test(plan_range_${option} EXIT 2 ERROR "--${option} must be [^\n]*, got -1000" ARGS plan --${option} -1000 -o ${plan_svg})
  endforeach()
  arbiter_cli_test(plan_stop_too_close EXIT 1
    OUTPUT "no trajectory: [^\n]*cannot stop before the stop object 'stop': braking at the planner's limits \\(-6.0 m/s\\^2, jerk 4.0 m/s\\^3\\) from 50.0 km/h needs 25.9 m, and the ego's front may go only 2.1 m"
    ARGS plan --stop-at 5 -o ${plan_svg})
  arbiter_cli_test(plan_leader_too_close EXIT 1
    OUTPUT "no trajectory: [^\n]*cannot keep the standstill distance of 4.0 m to the leader 'leader'"
    ARGS plan --leader-gap 8 --leader-speed 0 -o ${plan_svg})
  # Speeds in km/h on every line (the options take km/h), accelerations in m/s^2.
  arbiter_cli_test(plan_units EXIT 0 OUTPUT "ego 50.00 km/h.*at 5 s: +speed [0-9.]+ km/h, acceleration -?[0-9.]+ m/s\\^2"
    FILE ${CMAKE_CURRENT_BINARY_DIR}/plan-units.svg
    CONTENT "speed \\[km/h\\].*fill=\"#2a9d8f\">-6</text>.*fill=\"#2a9d8f\">4</text>"
    ARGS plan -o ${CMAKE_CURRENT_BINARY_DIR}/plan-units.svg)
  arbiter_cli_test(plan_json EXIT 0
    OUTPUT "\"at_horizon_end\": {[^}]*\"speed_kmh\".*\"check\": {[^}]*\"ok\": true.*\"planner\": {[^}]*\"status\": \"success\""
    ARGS plan --json -o ${plan_svg})
  arbiter_cli_test(plan_json_infeasible EXIT 1 OUTPUT "\"check\": null.*\"message\": \"Ipopt: [^\"]*cannot stop before"
    ARGS plan --json --stop-at 5 -o ${plan_svg})
endif()

# Help texts are wrapped (no line over 100 columns), and nothing a user runs or reads refers to
# files the repository does not have.
add_test(NAME cli.help_fits_a_terminal
  COMMAND sh -c "for c in map report demo export lint verify replay properties plan; do $<TARGET_FILE:arbiter> $c --help 2>&1 | awk -v c=$c 'length($0) > 100 { print \"too wide: \" c \": \" $0 }'; done")
set_tests_properties(cli.help_fits_a_terminal PROPERTIES FAIL_REGULAR_EXPRESSION "too wide")
add_test(NAME cli.no_reference_to_files_a_user_lacks
  COMMAND sh -c "for c in demo export lint verify replay report map plan properties; do $<TARGET_FILE:arbiter> $c --help 2>&1; done; $<TARGET_FILE:arbiter> --help; $<TARGET_FILE:arbiter> demo; grep -rn -e PAPER.md -e DESIGN.md ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/docs; true")
set_tests_properties(cli.no_reference_to_files_a_user_lacks PROPERTIES FAIL_REGULAR_EXPRESSION "PAPER[.]md|DESIGN[.]md")

# The map SVG has a legend (what each colour means) and a scale bar.
if(TARGET arbiter_geometry AND TARGET arbiter_simulation)
  set(town_osm ${CMAKE_CURRENT_BINARY_DIR}/legend-town.osm)
  add_test(NAME cli.map_svg_legend_and_scale_bar
    COMMAND sh -c "$<TARGET_FILE:arbiter> map generate --out ${town_osm} > /dev/null && $<TARGET_FILE:arbiter> map svg ${town_osm} -o ${CMAKE_CURRENT_BINARY_DIR}/legend-town.svg > /dev/null && cat ${CMAKE_CURRENT_BINARY_DIR}/legend-town.svg")
  set_tests_properties(cli.map_svg_legend_and_scale_bar PROPERTIES
    PASS_REGULAR_EXPRESSION "<g id='legend'.*lanelet \\(vehicles\\)</text>.*<g id='scale_bar'>.*[0-9]+ m</text>")
endif()

# Lanelet2 bounds: one of zero length is an error (exit 2, the file, the lanelet and the way
# named), one that crosses itself a warning.
if(TARGET arbiter_geometry)
  set(map_data ${CMAKE_CURRENT_SOURCE_DIR}/data)
  arbiter_cli_test(map_zero_length_bound EXIT 2
    ERROR "zero_length_bound.osm: error: lanelet 100: left bound way 10 has zero length"
    ARGS map info ${map_data}/zero_length_bound.osm)
  arbiter_cli_test(map_self_crossing_bound EXIT 0 OUTPUT "\"lanelets\""
    ERROR "2 warning.*self_crossing_bound.osm: warning: lanelet 100: left bound way 10 crosses itself \\(its segments 1 and 3\\).*lanelet 100: left bound crosses itself .*left out of routing"
    ARGS map info ${map_data}/self_crossing_bound.osm)
endif()

# The fault-injection campaign (docs/reliability.md): a short run must keep I1 on every tick whose
# contracts held, and must see ticks without a decision where a contract was breached on purpose
# (so its counting of them is alive).
if(TARGET arbiter_properties AND TARGET arbiter_behaviors)
  arbiter_cli_test(campaign_random EXIT 0
    OUTPUT "ticks: 20000 .*ticks without a decision, contracts kept: 0 .*a contract breached: [1-9][0-9]* of .*decisions neither verified nor trusted: 0 .*crashes \\(exceptions out of a tick\\): 0 .*missed: 0 .*campaign PASSED"
    ARGS campaign --ticks 20000 --seed 7)
  arbiter_cli_test(campaign_json EXIT 0 OUTPUT "\"crashes\": 0,.*\"passed\": true,.*\"ticksWithoutDecision\": 0,"
    ARGS campaign --ticks 2000 --json)
  arbiter_cli_test(campaign_hex_ticks EXIT 2 ERROR "--ticks: expected a whole number of ticks from 1 to 1000000000"
    ARGS campaign --ticks 0x10)
  arbiter_cli_test(campaign_rate_out_of_range EXIT 2 ERROR "--fault-rate: expected a probability from 0 to 1"
    ARGS campaign --fault-rate 1.5)
  arbiter_cli_test(campaign_map_needs_full_graph EXIT 2 ERROR "--map, --drive-ticks and --trace go with --graph full"
    ARGS campaign --map town)
endif()

# The closed-loop campaign (docs/reliability.md, "Closed loop"): a few hundred ticks of the full
# graph over three short drives of the town with faults five times as frequent as the default,
# so that most kinds take effect; every tick decides, nothing escapes a tick.
if(TARGET arbiter_simulation AND TARGET arbiter_properties)
  arbiter_cli_test(campaign_full EXIT 0
    OUTPUT "drives: 3, ticks: 400 .*ticks without a decision, contracts kept: 0 .*decisions whose command threw or overran: 0 .*run-time checks \\(I1-I6\\) failed, contracts kept: 0 .*crashes \\(exceptions out of a tick\\): 0 .*campaign PASSED"
    ARGS campaign --graph full --ticks 400 --drive-ticks 150 --seed 3 --fault-rate 0.05 --breach-rate 0.01)
  arbiter_cli_test(campaign_full_json EXIT 0
    OUTPUT "\"crashes\": 0,.*\"failedCommandDecisions\": 0,.*\"passed\": true,.*\"runtimeCheckFailures\": 0,.*\"ticksWithoutDecision\": 0,"
    ARGS campaign --graph full --ticks 100 --seed 4 --fault-rate 0.05 --json)
  arbiter_cli_test(campaign_full_missing_map EXIT 2 ERROR "no-such-map.osm"
    ARGS campaign --graph full --ticks 10 --map no-such-map.osm)
endif()

# `arbiter commonroad` (docs/commonroad.md): usage and bad input (exit 2, named), then two short
# real scenarios: --jobs 1 and 2 give the same results.json (timings aside), and two shards merge
# into the table of one run.
if(TARGET arbiter_simulation)
  set(cr_work ${CMAKE_CURRENT_BINARY_DIR}/commonroad)
  file(MAKE_DIRECTORY ${cr_work}/empty)
  arbiter_cli_test(commonroad_help EXIT 0
    OUTPUT "usage: arbiter commonroad FILE\\|DIR\\.\\.\\. \\[--reactive\\].*arbiter commonroad merge DIR.*exit codes: 0 every scenario"
    ARGS commonroad --help)
  arbiter_cli_test(commonroad_listed EXIT 0 OUTPUT "commonroad +run CommonRoad scenarios closed loop" ARGS --help)
  arbiter_cli_test(commonroad_empty_folder EXIT 2 ERROR "commonroad/empty: no \\.xml file in this folder"
    ARGS commonroad ${cr_work}/empty)
  arbiter_cli_test(commonroad_missing_file EXIT 2 ERROR "nowhere\\.xml: no such file or folder"
    ARGS commonroad ${cr_work}/nowhere.xml)
  arbiter_cli_test(commonroad_not_commonroad EXIT 2
    ERROR "two_lanes\\.osm: not a CommonRoad file"
    OUTPUT "two_lanes\\.osm \\| - \\| bad input"
    ARGS commonroad --out ${cr_work}/bad ${PROJECT_SOURCE_DIR}/test/geometry/data/two_lanes.osm)
  arbiter_cli_test(commonroad_bad_shard EXIT 2 ERROR "--shard needs I/N with 0 <= I < N, not '2/2'"
    ARGS commonroad --shard 2/2 ${cr_work}/empty)
  arbiter_cli_test(commonroad_merge_nothing EXIT 2 ERROR "empty: no results\\.json in it"
    ARGS commonroad merge ${cr_work}/empty)
  foreach(mode jobs shards)
    add_test(NAME cli.commonroad_${mode}
      COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/commonroad_batch.sh $<TARGET_FILE:arbiter>
        ${PROJECT_SOURCE_DIR}/../shared/data ${cr_work}/${mode} ${mode})
    set_tests_properties(cli.commonroad_${mode} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  endforeach()
endif()
