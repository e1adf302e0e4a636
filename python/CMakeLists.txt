# The Python module `laserseq` (pybind11, Debian's pybind11-dev): a package folder laserseq/ with the
# extension _laserseq, in ${PROJECT_BINARY_DIR}/python (importable from the build tree with
# PYTHONPATH=build/release/python) and installed into LASERSEQ_PYTHON_INSTALL_DIR under the prefix.
#
# The interpreter: Python3_EXECUTABLE when given, else Debian's /usr/bin/python3 when it exists (it has
# python3-numpy and python3-pytest; a pyenv or venv python3 first on PATH may have neither), else the first
# python3 found. The module is built for that interpreter's ABI, and the tests run with it.

if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
      "The Python interpreter the module is built for and its tests run with")
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  set(PYBIND11_FINDPYTHON ON)  # pybind11 uses the Python3 found above, not its own search
  find_package(pybind11 2.10 CONFIG)  # pybind11-dev
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "laserseq: the Python module is not built (needs python3-dev and pybind11-dev: scripts/deps.sh)")
  return()
endif()

set(LASERSEQ_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages" CACHE STRING
    "Where the package laserseq is installed, relative to the prefix (put it on PYTHONPATH)")
set(LASERSEQ_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/laserseq)

# Two translation units of the bindings (light) and one of the pipeline over Python callbacks (the
# template instantiations), so that -j2 compiles them side by side.
pybind11_add_module(laserseq_python MODULE NO_EXTRAS src/module.cpp src/callbacks.cpp src/custom_planning.cpp)
target_link_libraries(laserseq_python PRIVATE laserseq::laserseq laserseq::planning)
set_target_properties(laserseq_python PROPERTIES
  OUTPUT_NAME _laserseq
  LIBRARY_OUTPUT_DIRECTORY ${LASERSEQ_PYTHON_PACKAGE_DIR})
laserseq_set_warnings(laserseq_python)
# The package's Python files next to the extension (copied again when they change).
foreach(_file __init__.py)
  configure_file(laserseq/${_file} ${LASERSEQ_PYTHON_PACKAGE_DIR}/${_file} COPYONLY)
endforeach()

install(TARGETS laserseq_python LIBRARY DESTINATION ${LASERSEQ_PYTHON_INSTALL_DIR}/laserseq)
install(FILES laserseq/__init__.py DESTINATION ${LASERSEQ_PYTHON_INSTALL_DIR}/laserseq)

if(LASERSEQ_BUILD_TESTS)
  # One ctest per test file, each a pytest run with the interpreter the module was built for. A missing
  # numpy or pytest fails the test with Python's message (scripts/deps.sh --tests installs them).
  set(_tests ${PROJECT_SOURCE_DIR}/tests/python)
  set(_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "PYTHONDONTWRITEBYTECODE=1")
  if(TARGET laserseq_tool)
    list(APPEND _env "LASERSEQ_TOOL=$<TARGET_FILE:laserseq_tool>")
  endif()
  foreach(_name plan_matches_tool callback_errors cancel_deadline extensions kinematics bad_input files urdf)
    add_test(NAME python_${_name}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${_tests}/test_${_name}.py
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python_${_name} PROPERTIES ENVIRONMENT "${_env}" TIMEOUT 600)
  endforeach()
  # The install tree: cmake --install into a scratch prefix, then import the package from there.
  add_test(NAME python_install_tree
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install_tree
      -DPYTHON=${Python3_EXECUTABLE} -DSITE=${LASERSEQ_PYTHON_INSTALL_DIR} -DCONFIG=$<CONFIG>
      -P ${_tests}/install_tree.cmake)
  set_tests_properties(python_install_tree PROPERTIES TIMEOUT 300)
endif()
