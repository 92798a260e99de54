arbiter_test(geometry_tests
  SOURCES loader_test.cpp routing_test.cpp collision_test.cpp traffic_rules_test.cpp corridor_test.cpp
  LIBRARIES arbiter::geometry)

# Licence guard for CGAL (issue 6): run by scripts/test through ctest.
add_test(NAME geometry_cgal_licences
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_cgal_licences.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER})

# The CLI: a broken file exits 2 with the loader's message naming file, element and problem;
# the handmade map routes with one lane change.
add_test(NAME geometry_cli_map_bad_input
  COMMAND sh -c "out=$($<TARGET_FILE:arbiter> map info ${CMAKE_CURRENT_SOURCE_DIR}/data/broken/missing_node.osm 2>&1); code=$?; echo \"$out\"; [ $code -eq 2 ] && echo \"$out\" | grep -q 'way 10: refers to missing node 99'")
add_test(NAME geometry_cli_map_route
  COMMAND sh -c "$<TARGET_FILE:arbiter> map route ${CMAKE_CURRENT_SOURCE_DIR}/data/two_lanes.osm --origin 49.0005,8.4005 --from 25,5,0 --to 175,1.5 | tee /dev/stderr | grep -q '\"lane_changes\": 1'")
add_test(NAME geometry_cli_map_svg
  COMMAND sh -c "$<TARGET_FILE:arbiter> map svg ${CMAKE_CURRENT_SOURCE_DIR}/data/two_lanes.osm --origin 49.0005,8.4005 --from 25,5,0 --to 175,1.5 --corridors -o ${CMAKE_CURRENT_BINARY_DIR}/two_lanes.svg && grep -q \"id='corridor1'\" ${CMAKE_CURRENT_BINARY_DIR}/two_lanes.svg")
add_test(NAME geometry_cli_map_rules
  COMMAND sh -c "$<TARGET_FILE:arbiter> map rules ${CMAKE_CURRENT_SOURCE_DIR}/data/cr_crossing.xml --lanelet 12 | tee /dev/stderr | grep -q '\"basis\": \"signs\"'")
add_test(NAME geometry_cli_map_rules_unknown_lanelet
  COMMAND sh -c "out=$($<TARGET_FILE:arbiter> map rules ${CMAKE_CURRENT_SOURCE_DIR}/data/cr_crossing.xml --lanelet 99 2>&1); code=$?; echo \"$out\"; [ $code -eq 2 ] && echo \"$out\" | grep -q 'no lanelet 99'")
# An error flood is printed as the first 20 errors of each kind and a count.
add_test(NAME geometry_cli_map_error_flood
  COMMAND sh -c "out=$($<TARGET_FILE:arbiter> map info ${CMAKE_CURRENT_SOURCE_DIR}/data/broken/flood.osm 2>&1); code=$?; echo \"$out\"; [ $code -eq 2 ] && [ $(echo \"$out\" | grep -c '^  .*error: way [0-9]*: refers to missing node') -eq 20 ] && echo \"$out\" | grep -q '... and 10 more errors like: way #: refers to missing node #'")
# map info counts what the CommonRoad loader reads beyond lanelets: the crossing's intersection
# and stop line, the two-way lanelets of cr_users.xml, the set-based states of cr_set_based_2018b.xml.
add_test(NAME geometry_cli_map_info_counts
  COMMAND sh -c "d=${CMAKE_CURRENT_SOURCE_DIR}/data; a=$($<TARGET_FILE:arbiter> map info $d/cr_crossing.xml) && b=$($<TARGET_FILE:arbiter> map info $d/cr_users.xml) && c=$($<TARGET_FILE:arbiter> map info $d/cr_set_based_2018b.xml) && echo \"$a$b$c\" && echo \"$a\" | grep -q '\"intersections\": 1,' && echo \"$a\" | grep -q '\"stop_lines\": 1,' && echo \"$b\" | grep -q '\"two_way_lanelets\": 2,' && echo \"$c\" | grep -q '\"set_based_states\": 4,'")
# --lenient loads what can be used and names every element it leaves out, as a warning.
add_test(NAME geometry_cli_map_lenient
  COMMAND sh -c "out=$($<TARGET_FILE:arbiter> map info --lenient ${CMAKE_CURRENT_SOURCE_DIR}/data/broken/missing_node.osm 2>&1); code=$?; echo \"$out\"; [ $code -eq 0 ] && echo \"$out\" | grep -q 'warning: way 10: refers to missing node 99 (left out)' && echo \"$out\" | grep -q 'warning: lanelet 100: .* (left out)' && echo \"$out\" | grep -q '\"left_out\": 2'")
# Degenerate bounds are warned in map info and left out of routing, never silently; a Lanelet2
# bound of zero length is an error (left out and named with --lenient).
add_test(NAME geometry_cli_map_degenerate_bounds
  COMMAND sh -c "out=$($<TARGET_FILE:arbiter> map info --lenient ${CMAKE_CURRENT_SOURCE_DIR}/data/degenerate.osm --origin 49.0005,8.4005 2>&1); code=$?; echo \"$out\"; [ $code -eq 0 ] && echo \"$out\" | grep -q 'warning: lanelet 1002: its bounds cross each other' && echo \"$out\" | grep -q 'warning: lanelet 1003: right bound way 107 has zero length.*(left out)' && echo \"$out\" | grep -q '\"left_out\": 1'")
# arbiter drive --lenient reports the map's warnings and left-out elements as arbiter map does
# (the same geometry::reportLoadIssues).
add_test(NAME geometry_cli_drive_lenient_names_what_it_left_out
  COMMAND sh -c "out=$($<TARGET_FILE:arbiter> drive --map ${CMAKE_CURRENT_SOURCE_DIR}/data/degenerate.osm --origin 49.0005,8.4005 --lenient --from 1000 --to 1001 --time-limit 0.5 --out ${CMAKE_CURRENT_BINARY_DIR}/drive_lenient 2>&1); code=$?; echo \"$out\"; [ $code -le 1 ] && echo \"$out\" | grep -q 'arbiter drive: .*degenerate.osm: 3 warning(s), 1 element(s) left out' && echo \"$out\" | grep -q 'warning: lanelet 1003: right bound way 107 has zero length.*(left out)' && echo \"$out\" | grep -q 'warning: lanelet 1002: its bounds cross each other'")
# A route to a point on a degenerate lanelet is refused (exit 2), naming the lanelet and why.
add_test(NAME geometry_cli_map_route_to_degenerate_lanelet
  COMMAND sh -c "out=$($<TARGET_FILE:arbiter> map route --lenient ${CMAKE_CURRENT_SOURCE_DIR}/data/degenerate.osm --origin 49.0005,8.4005 --from 10,1 --to 5,21.75 2>&1); code=$?; echo \"$out\"; [ $code -eq 2 ] && echo \"$out\" | grep -q 'goal 5,21.75 is not on a lanelet cars may drive (it lies on lanelet 1002, left out of routing'")
# map svg draws a degenerate lanelet apart, in the legend too.
add_test(NAME geometry_cli_map_svg_degenerate_lanelet
  COMMAND sh -c "$<TARGET_FILE:arbiter> map svg --lenient ${CMAKE_CURRENT_SOURCE_DIR}/data/degenerate.osm --origin 49.0005,8.4005 -o ${CMAKE_CURRENT_BINARY_DIR}/degenerate.svg 2>/dev/null && grep -q \"class='degenerate'.*lanelet 1002 road: degenerate bounds, left out of routing\" ${CMAKE_CURRENT_BINARY_DIR}/degenerate.svg && grep -q 'lanelet left out of routing (degenerate bounds)' ${CMAKE_CURRENT_BINARY_DIR}/degenerate.svg")
