find_package(nlohmann_json 3 REQUIRED)
arbiter_test(simulation_tests
  SOURCES town_test.cpp lane_corridor_test.cpp vehicle_test.cpp idm_test.cpp drive_test.cpp recording_test.cpp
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
