# The page script of `arbiter view` (docs/viewer.md), built with node when node and npm are
# found: `npm ci` installs the locked packages into tools/view/node_modules (a build output, not
# committed; it prefers the npm cache, so a machine that built once builds offline), esbuild
# bundles src/ into share/arbiter/view/viewer.js beside bin/, where `arbiter view` finds it.
# Without node the rest of arbiter builds and `arbiter view` says the script is missing.
find_program(ARBITER_NODE node)
find_program(ARBITER_NPM npm)
set(ARBITER_VIEW_BUNDLE ${PROJECT_BINARY_DIR}/share/arbiter/view/viewer.js)
set(view_dir ${CMAKE_CURRENT_SOURCE_DIR})
if(ARBITER_NODE AND ARBITER_NPM)
  set(stamp ${view_dir}/node_modules/.arbiter-npm-ci.stamp)
  add_custom_command(OUTPUT ${stamp}
    COMMAND ${ARBITER_NPM} ci --prefer-offline --no-audit --no-fund --loglevel=error
    COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
    DEPENDS ${view_dir}/package.json ${view_dir}/package-lock.json
    WORKING_DIRECTORY ${view_dir}
    COMMENT "npm ci (tools/view)"
    VERBATIM)
  file(GLOB view_sources CONFIGURE_DEPENDS ${view_dir}/src/*)
  add_custom_command(OUTPUT ${ARBITER_VIEW_BUNDLE}
    COMMAND ${ARBITER_NODE} ${view_dir}/build.mjs ${ARBITER_VIEW_BUNDLE}
    DEPENDS ${stamp} ${view_sources} ${view_dir}/build.mjs
    WORKING_DIRECTORY ${view_dir}
    COMMENT "bundling the viewer page (esbuild)"
    VERBATIM)
  add_custom_target(arbiter_view_bundle ALL DEPENDS ${ARBITER_VIEW_BUNDLE})
  add_dependencies(arbiter arbiter_view_bundle)
  install(FILES ${ARBITER_VIEW_BUNDLE} DESTINATION ${CMAKE_INSTALL_DATADIR}/arbiter/view)
else()
  message(STATUS "node/npm not found: arbiter view will have no page script")
endif()
