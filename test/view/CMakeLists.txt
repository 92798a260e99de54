# The viewer (tools/view, tools/src/view_command.cpp; docs/viewer.md).
#  - view_fixtures writes a short drive of the real experiment graph on the embedded town, a
#    two-run batch and a 2,002-node abstract graph's trace (fixture view_traces);
#  - view.pages runs `arbiter view` on them, view.real_drive runs two real `arbiter drive`
#    scenarios and views them (fixtures view_pages, view_real);
#  - cli.view_* check bad input (exit 2, the file, the line and what is wrong);
#  - view.unit (node --test) and view.lint (eslint) check the page's sources;
#  - view.browser loads the pages in Debian's chromium (puppeteer-core): skipped with a message
#    when chromium is not installed.
if(NOT (TARGET arbiter_simulation AND TARGET arbiter_behaviors AND TARGET arbiter_verification))
  return()
endif()

find_package(nlohmann_json 3 REQUIRED)
add_executable(view_fixtures view_fixtures.cpp)
target_link_libraries(view_fixtures PRIVATE arbiter::simulation arbiter::behaviors arbiter::verification
  nlohmann_json::nlohmann_json)
set_target_properties(view_fixtures PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/test-bin)
arbiter_warnings(view_fixtures)

set(out ${CMAKE_CURRENT_BINARY_DIR}/fixtures)
add_test(NAME view.fixtures COMMAND ${CMAKE_COMMAND} -E env $<TARGET_FILE:view_fixtures> ${out})
set_tests_properties(view.fixtures PROPERTIES FIXTURES_SETUP view_traces)

set(view_dir ${PROJECT_SOURCE_DIR}/tools/view)
set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)
arbiter_cli_test(view_help EXIT 0 OUTPUT "usage: arbiter view DIR" ARGS view --help)
arbiter_cli_test(view_missing EXIT 2 ERROR "no-such-dir: does not exist" ARGS view ${data}/no-such-dir)
arbiter_cli_test(view_bad_option EXIT 2 ERROR "unknown option --bogus" ARGS view --bogus ${data})
arbiter_cli_test(view_bad_port EXIT 2 ERROR "--serve: \"http\" is not a port" ARGS view ${data}/kernel-trace.jsonl --serve http)
arbiter_cli_test(drive_live_bad_port EXIT 2 ERROR "--live needs a port \\(1-65535\\), not '0'" ARGS drive --live 0)
arbiter_cli_test(drive_live_not_a_port EXIT 2 ERROR "--live needs a non-negative integer, not 'http'" ARGS drive --live http)
arbiter_cli_test(view_empty_dir EXIT 2 ERROR "empty-dir: no trace.jsonl in it or in its subfolders" ARGS view ${data}/empty-dir)

if(NOT ARBITER_NODE)
  return()
endif()
# Bad input needs the page script (the command checks it first): these run where node is found.
arbiter_cli_test(view_kernel_trace_without_graph EXIT 2
  ERROR "kernel-trace.jsonl: a kernel trace needs its graph: give --graph"
  ARGS view ${data}/kernel-trace.jsonl --out ${CMAKE_CURRENT_BINARY_DIR}/never.html)
arbiter_cli_test(view_node_count EXIT 2
  ERROR "kernel-trace.jsonl: line 1: decision.nodes: 2 records, the graph has 3 nodes"
  ARGS view ${data}/kernel-trace.jsonl --graph ${data}/three-nodes.json --out ${CMAKE_CURRENT_BINARY_DIR}/never.html)
arbiter_cli_test(view_bad_json EXIT 2 ERROR "bad-json/trace.jsonl: line 3: not JSON"
  ARGS view ${data}/bad-json)
arbiter_cli_test(view_bad_record EXIT 2 ERROR "bad-record/trace.jsonl:line 2: nodes\\[1\\].invocation: unknown value"
  ARGS view ${data}/bad-record)
arbiter_cli_test(view_wrong_nodes EXIT 2 ERROR "wrong-nodes/trace.jsonl: line 1: nodes\\[1\\]: the trace names \"Park\", its graph has \"ParkNearGoal\""
  ARGS view ${data}/wrong-nodes --no-map)
arbiter_cli_test(view_unknown_graph EXIT 2 ERROR "unknown graph kind \"tiny\""
  ARGS view ${data}/unknown-graph)

set(pages ${CMAKE_CURRENT_BINARY_DIR}/pages)
add_test(NAME view.pages COMMAND sh -c
  "set -e; rm -rf '${pages}'; mkdir -p '${pages}'; cp -r '${out}/drive' '${out}/full' '${out}/batch' '${out}/large' '${pages}/'; \
   $<TARGET_FILE:arbiter> view '${pages}/drive' | grep -q 'drive/view.html'; \
   $<TARGET_FILE:arbiter> view '${pages}/full' | grep -q 'full/view.html'; \
   $<TARGET_FILE:arbiter> view '${pages}/batch' | grep -q 'batch/index.html'; \
   test -s '${pages}/batch/east/view.html'; test -s '${pages}/batch/west/view.html'; \
   $<TARGET_FILE:arbiter> view '${pages}/large/trace.jsonl' --out '${pages}/large/view.html'; \
   grep -q 'id=\"arbiter-view-data\"' '${pages}/drive/view.html'; \
   ! grep -q 'src=\"http' '${pages}/drive/view.html'")
set_tests_properties(view.pages PROPERTIES FIXTURES_REQUIRED view_traces FIXTURES_SETUP view_pages)
# Real `arbiter drive` runs and their pages: the scenario cut-in (the full graph on the highway:
# FollowHighwayLane, SafeStop while the car cuts in, FollowHighwayLane again) into real/, and
# unavoidable (EmergencyStop against EvadeObject by expected damage, then the collision) into
# emergency/. A drive's own verdict (unavoidable ends with exit 1) is the drive tests' business;
# here each must run and write a trace that `arbiter view` reads.
add_test(NAME view.real_drive COMMAND sh -c
  "set -e; rm -rf '${pages}/real' '${pages}/emergency'; \
   status=0; $<TARGET_FILE:arbiter> drive --scenario cut-in --out '${pages}/real' || status=$?; [ $status -le 1 ]; \
   status=0; $<TARGET_FILE:arbiter> drive --scenario unavoidable --out '${pages}/emergency' || status=$?; [ $status -le 1 ]; \
   $<TARGET_FILE:arbiter> view '${pages}/real' | grep -q 'real/view.html'; \
   $<TARGET_FILE:arbiter> view '${pages}/emergency' | grep -q 'emergency/view.html'")
set_tests_properties(view.real_drive PROPERTIES FIXTURES_REQUIRED view_pages FIXTURES_SETUP view_real)

add_test(NAME view.unit COMMAND ${ARBITER_NODE} --test ${view_dir}/test/unit/)
add_test(NAME view.lint COMMAND ${view_dir}/node_modules/.bin/eslint --max-warnings 0 src test build.mjs eslint.config.mjs
  WORKING_DIRECTORY ${view_dir})

# The browser tests: exit 77 (skipped) with a message when chromium is missing.
add_test(NAME view.browser COMMAND ${ARBITER_NODE} ${view_dir}/test/browser.mjs ${pages} ${CMAKE_CURRENT_BINARY_DIR}/screenshots $<TARGET_FILE:arbiter>)
set_tests_properties(view.browser PROPERTIES FIXTURES_REQUIRED "view_pages;view_real" SKIP_RETURN_CODE 77 TIMEOUT 300
  RUN_SERIAL TRUE)
