# The one list of laserseq's dependencies. Each comes from a Debian package (name in the comment) and is
# found with find_package; nothing is downloaded or vendored. scripts/deps.sh installs the same packages.

# Needed by the public headers, so also re-found by laserseqConfig.cmake (find_dependency).
macro(laserseq_find_core_dependencies)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)      # libeigen3-dev
  find_package(NLopt 2.7 REQUIRED)                 # libnlopt-dev, libnlopt-cxx-dev
  find_package(nlohmann_json 3.11 REQUIRED)        # nlohmann-json3-dev (file I/O, linked privately)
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
