# The one list of laserseq's dependencies. Each comes from a Debian package (name in the comment) and is
# found with find_package; nothing is downloaded or vendored. scripts/deps.sh installs the same packages.

# Needed by the public headers, so also re-found by laserseqConfig.cmake (find_dependency).
macro(laserseq_find_core_dependencies)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)      # libeigen3-dev
  find_package(NLopt 2.7 REQUIRED)                 # libnlopt-dev, libnlopt-cxx-dev
  find_package(nlohmann_json 3.11 REQUIRED)        # nlohmann-json3-dev (file I/O, linked privately)
  find_package(urdfdom REQUIRED)                   # liburdfdom-dev (URDF robots, linked privately)
endmacro()

# The collision module (laserseq::collision) only; re-found by laserseqConfig.cmake for its users.
macro(laserseq_find_collision_dependencies)
  find_package(ccd REQUIRED)                       # libccd-dev
  find_package(fcl 0.7 REQUIRED)                   # libfcl-dev (target fcl)
endmacro()

# The command-line tool only.
macro(laserseq_find_tool_dependencies)
  find_package(CLI11 2.1 REQUIRED)                 # libcli11-dev
endmacro()

macro(laserseq_find_test_dependencies)
  find_package(GTest 1.12 REQUIRED)                # libgtest-dev
endmacro()

macro(laserseq_find_benchmark_dependencies)
  find_package(benchmark 1.7 REQUIRED)             # libbenchmark-dev
endmacro()

# three.js for the plan report (`laserseq report`, `laserseq plan --report`): Debian's libjs-three, read at
# configure time and embedded into the tool (its text goes into the page; nothing is downloaded, and no copy
# is kept in the repository). Without it the tool still builds, and the report command fails saying why.
macro(laserseq_find_report_dependencies)
  find_file(LASERSEQ_THREE_JS three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH
            DOC "three.js (libjs-three), embedded into the plan report")
  find_file(LASERSEQ_THREE_ORBIT_CONTROLS_JS OrbitControls.js PATHS /usr/share/javascript/three/examples/js/controls
            NO_DEFAULT_PATH DOC "three.js's OrbitControls (libjs-three), embedded into the plan report")
  if(NOT EXISTS "${LASERSEQ_THREE_JS}" OR NOT EXISTS "${LASERSEQ_THREE_ORBIT_CONTROLS_JS}")
    message(WARNING "three.js not found (Debian package libjs-three, scripts/deps.sh): `laserseq report` and "
                    "`laserseq plan --report` will fail, and so will the report's browser test")
  endif()
endmacro()
