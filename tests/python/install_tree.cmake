# ctest python_install_tree: installs the build into a scratch prefix and imports the package from there
# (PYTHONPATH=<prefix>/<LASERSEQ_PYTHON_INSTALL_DIR>), checking that it is the installed copy that loads and
# that it works: kinematics, files and a small plan.
# Arguments: BUILD_DIR, PREFIX, PYTHON, SITE (relative to PREFIX), CONFIG.
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX} --config ${CONFIG}
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
set(_site ${PREFIX}/${SITE})
if(NOT EXISTS ${_site}/laserseq/__init__.py)
  message(FATAL_ERROR "the package is not installed in ${_site}/laserseq")
endif()
set(_script [=[
import os, sys
import laserseq
site = os.path.realpath(sys.argv[1])
where = os.path.realpath(laserseq._laserseq.__file__)
assert where.startswith(site + os.sep), "imported " + where + ", not the installed copy under " + site
contours, cell = laserseq.example("sheet")
system = laserseq.System(cell)
q = 0.5 * (system.lower + system.upper)
assert len(system.inverse(system.forward(q), q[6:])) >= 1
assert laserseq.parse_cell(cell.to_json()).name == cell.name
r = laserseq.plan(contours, cell, samples=8, entry_candidates=16, samples_per_layer=8)
assert r.ok, r.message
assert r.check().ok
print("installed laserseq", laserseq.__version__, "from", where, ":", r.status, len(r.order), "contours")
]=])
execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${_site} PYTHONDONTWRITEBYTECODE=1
                        ${PYTHON} -c "${_script}" ${_site}
                WORKING_DIRECTORY ${PREFIX}  # not the build tree: python -c looks in the working directory first
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "importing the installed package failed (${rc})")
endif()
