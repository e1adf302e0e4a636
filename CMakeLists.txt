cmake_minimum_required(VERSION 3.25)
project(laserseq VERSION 0.1.0 LANGUAGES CXX
  DESCRIPTION "Processing-order planning for remote laser cutting and welding cells")

# Options default to ON only when laserseq is the top-level project, so that a parent project that
# adds us with add_subdirectory() does not build our tests, benchmarks and examples.
string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" LASERSEQ_TOP_LEVEL)
option(LASERSEQ_BUILD_TESTS "Build the GoogleTest suite" ${LASERSEQ_TOP_LEVEL})
option(LASERSEQ_BUILD_BENCHMARKS "Build the Google Benchmark kernels and end-to-end programs" ${LASERSEQ_TOP_LEVEL})
option(LASERSEQ_BUILD_EXAMPLES "Build the example programs" ${LASERSEQ_TOP_LEVEL})
option(LASERSEQ_BUILD_TOOL "Build the laserseq command-line tool" ${LASERSEQ_TOP_LEVEL})
option(LASERSEQ_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LASERSEQ_BUILD_FUZZERS "Build the libFuzzer harnesses of the readers (clang; see scripts/fuzz.sh)" OFF)
option(LASERSEQ_BUILD_PYTHON "Build the Python module (pybind11; when python3-dev and pybind11-dev are found)"
       ${LASERSEQ_TOP_LEVEL})

if(LASERSEQ_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)         # before any target names CMAKE_INSTALL_INCLUDEDIR
include(laserseqDependencies)   # every find_package of the project, in one place
include(laserseqWarnings)
include(laserseqTestFlags)      # the tests' and examples' optimisation (laserseq_set_test_optimization)

laserseq_find_core_dependencies()

add_library(laserseq
  src/core/input_file.cpp
  src/gtsp/tsplib.cpp
  src/geometry/workpiece.cpp
  src/io/json_util.cpp
  src/io/contours_file.cpp
  src/io/cell_file.cpp
  src/io/plan_file.cpp
  src/io/svg.cpp
  src/io/example_cell.cpp
  src/io/program.cpp
  src/io/urdf.cpp
)
add_library(laserseq::laserseq ALIAS laserseq)
target_compile_features(laserseq PUBLIC cxx_std_20)
target_include_directories(laserseq PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(laserseq PUBLIC Eigen3::Eigen NLopt::nlopt)
target_link_libraries(laserseq PRIVATE nlohmann_json::nlohmann_json urdfdom::urdfdom_model console_bridge::console_bridge)
set_target_properties(laserseq PROPERTIES EXPORT_NAME laserseq POSITION_INDEPENDENT_CODE ON)
laserseq_set_warnings(laserseq)

# Modules with a compiled part of their own (and, for collision, a dependency of its own) add their
# targets from src/<module>/CMakeLists.txt.
foreach(module collision sequencing planning report)
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/${module}/CMakeLists.txt)
    add_subdirectory(src/${module})
  endif()
endforeach()

# The C API, liblaserseq_c.so (include/laserseq/c_api.h; src/c_api/CMakeLists.txt).
option(LASERSEQ_BUILD_C_API "Build the C API shared library laserseq::c_api" ON)
if(LASERSEQ_BUILD_C_API AND TARGET laserseq_planning)
  add_subdirectory(src/c_api)
endif()

if(LASERSEQ_BUILD_TOOL)
  laserseq_find_tool_dependencies()
  add_subdirectory(src/tool)
endif()

if(LASERSEQ_BUILD_TESTS)
  enable_testing()
  laserseq_find_test_dependencies()
  add_subdirectory(tests)
endif()

if(LASERSEQ_BUILD_BENCHMARKS)
  laserseq_find_benchmark_dependencies()
  add_subdirectory(benchmarks)
endif()

if(LASERSEQ_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(LASERSEQ_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# The Python module (python/CMakeLists.txt). Not under the sanitizers: a Python interpreter loads an
# ASan-built module only with libasan preloaded (LD_PRELOAD).
if(LASERSEQ_BUILD_PYTHON AND NOT LASERSEQ_SANITIZE AND NOT LASERSEQ_BUILD_FUZZERS)
  add_subdirectory(python)
endif()

include(laserseqInstall)
