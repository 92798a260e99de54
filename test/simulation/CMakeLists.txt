find_package(nlohmann_json 3 REQUIRED)
arbiter_test(simulation_tests
  SOURCES town_test.cpp lane_corridor_test.cpp vehicle_test.cpp idm_test.cpp drive_test.cpp traffic_test.cpp
    recording_test.cpp
  LIBRARIES arbiter::simulation nlohmann_json::nlohmann_json)

# `arbiter map generate` writes a file that `arbiter map info` reads back strictly (exit 0), with
# the town's parking lots and traffic lights; a missing --out is a usage error (exit 2).
add_test(NAME simulation_cli_map_generate
  COMMAND sh -c "$<TARGET_FILE:arbiter> map generate --out ${CMAKE_CURRENT_BINARY_DIR}/town.osm && $<TARGET_FILE:arbiter> map info ${CMAKE_CURRENT_BINARY_DIR}/town.osm | tee /dev/stderr | grep -q '\"parking\": 3' && $<TARGET_FILE:arbiter> map info ${CMAKE_CURRENT_BINARY_DIR}/town.osm | grep -q '\"traffic_light\": 13'")
add_test(NAME simulation_cli_map_generate_usage
  COMMAND sh -c "$<TARGET_FILE:arbiter> map generate; [ $? -eq 2 ]")

# PAPER.md's point E through the real behaviors on the town.
arbiter_test(simulation_point_e_tests
  SOURCES point_e_test.cpp
  LIBRARIES arbiter::simulation arbiter::behaviors)

# The highway behaviors on the town's highway: merging from the on-ramp, following, exiting.
arbiter_test(simulation_highway_tests
  SOURCES highway_test.cpp
  LIBRARIES arbiter::simulation arbiter::behaviors)

# The paper's experiment closed loop on the town (about 50 s): the default route from the parking
# lot back to it, with traffic, ends parked at the goal; exit 0 means no collision, no tick
# without a decision, no invariant violation and no contract breach (docs/experiment.md).
add_test(NAME simulation_cli_experiment_reaches_its_goal
  COMMAND sh -c "$<TARGET_FILE:arbiter> drive --graph experiment --out ${CMAKE_CURRENT_BINARY_DIR}/experiment --json > ${CMAKE_CURRENT_BINARY_DIR}/experiment.json && grep -q '\"goal_reached\": true' ${CMAKE_CURRENT_BINARY_DIR}/experiment.json && grep -q '\"collisions\": 0,' ${CMAKE_CURRENT_BINARY_DIR}/experiment.json")
set_tests_properties(simulation_cli_experiment_reaches_its_goal PROPERTIES TIMEOUT 600)
# The same for `arbiter drive` with no options: the full graph's longer default route (garage,
# town, highway from the on-ramp to the exit, back to the lot) with traffic.
add_test(NAME simulation_cli_default_drive_reaches_its_goal
  COMMAND sh -c "$<TARGET_FILE:arbiter> drive --out ${CMAKE_CURRENT_BINARY_DIR}/default-drive --json > ${CMAKE_CURRENT_BINARY_DIR}/default-drive.json && grep -q '\"goal_reached\": true' ${CMAKE_CURRENT_BINARY_DIR}/default-drive.json && grep -q '\"collisions\": 0,' ${CMAKE_CURRENT_BINARY_DIR}/default-drive.json")
set_tests_properties(simulation_cli_default_drive_reaches_its_goal PROPERTIES TIMEOUT 600)

# The town scenarios in closed loop (issue #12's emergency situations, #13's scripted events).
arbiter_test(simulation_scenario_tests
  SOURCES scenario_test.cpp
  LIBRARIES arbiter::simulation arbiter::behaviors)

# `arbiter drive --scenario`: an unknown name is bad input (exit 2) named with the valid ones; the
# unavoidable scenario collides by design (exit 1); the false alarm drives on (exit 0); --help
# lists every scenario.
add_test(NAME simulation_cli_drive_scenario_unknown
  COMMAND sh -c "$<TARGET_FILE:arbiter> drive --scenario evade-bicycle 2>&1 | tee /dev/stderr | grep -q \"unknown scenario 'evade-bicycle' (valid: evade-pedestrian, evade-blocked, unavoidable, false-alarm, cut-in, blocked-lane, stalled-car)\" && { $<TARGET_FILE:arbiter> drive --scenario evade-bicycle >/dev/null 2>&1; [ $? -eq 2 ]; }")
add_test(NAME simulation_cli_drive_scenario_exit_codes
  COMMAND sh -c "$<TARGET_FILE:arbiter> drive --scenario unavoidable --out ${CMAKE_CURRENT_BINARY_DIR}/scenario-unavoidable; [ $? -eq 1 ] && grep -q '\"collisions\": 1' ${CMAKE_CURRENT_BINARY_DIR}/scenario-unavoidable/summary.json && $<TARGET_FILE:arbiter> drive --scenario false-alarm --out ${CMAKE_CURRENT_BINARY_DIR}/scenario-false-alarm")
add_test(NAME simulation_cli_drive_help_lists_the_scenarios
  COMMAND sh -c "h=$($<TARGET_FILE:arbiter> drive --help) && for s in evade-pedestrian evade-blocked unavoidable false-alarm cut-in blocked-lane stalled-car; do echo \"$h\" | grep -q \"^  $s \" || { echo missing $s; exit 1; }; done")

# CommonRoad benchmark runs (docs/commonroad.md): costs, the at-fault rule, the solution file,
# handmade files of every goal kind, one short real scenario.
find_package(pugixml REQUIRED)
arbiter_test(simulation_commonroad_tests
  SOURCES commonroad_run_test.cpp
  LIBRARIES arbiter::simulation pugixml::pugixml)
