cmake_minimum_required(VERSION 3.25)
# Script mode: `cmake --install` into a staging folder (DESTDIR) with the configured prefix, then
# checks that the package landed in a folder Debian's python3 searches for that prefix, and
# that the installed copy alone imports, ticks a graph and proves it (a fresh python3, started
# outside the build tree, with that folder added the way `site` adds site-packages).
file(REMOVE_RECURSE ${WORK_DIR})
set(stage ${WORK_DIR}/stage)
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err WORKING_DIRECTORY ${WORK_DIR})
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()
file(MAKE_DIRECTORY ${WORK_DIR})
run(${CMAKE_COMMAND} -E env DESTDIR=${stage} ${CMAKE_COMMAND} --install ${ARBITER_BINARY_DIR} --prefix ${PREFIX})
set(site ${PREFIX}/${PYTHON_DIR})
run(${PYTHON} -c "
import site, sys
searched = site.getsitepackages() + site.getsitepackages([r'${PREFIX}'])
assert r'${site}' in searched, f'${site} is not searched by {sys.executable}: {searched}'
print('installed into', r'${site}', '(searched by', sys.executable + ')')
")
run(${CMAKE_COMMAND} -E env --unset=PYTHONPATH ${PYTHON} -c "
import site
site.addsitedir(r'${stage}${site}')
import arbiter
assert arbiter.__file__.startswith(r'${stage}'), arbiter.__file__

class Stop(arbiter.Behavior):
    def invocation(self, env, t): return True
    def commitment(self, env, t): return False
    def command(self, env, t): return 'stop'

root = arbiter.PriorityArbitrator('Root')
root.add_option(Stop('SafeStop', arbiter.Contracts.last_resort()))
graph = arbiter.Graph(root)
assert graph.tick(None, 0.0).command == 'stop'
assert arbiter.verify(graph).holds
print('the installed package imports, ticks and verifies:', arbiter.__file__)
")
