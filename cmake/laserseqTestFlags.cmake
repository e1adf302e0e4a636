# Optimisation of the programs that only this project's own build makes: the test executables, the tests'
# helper programs and the examples. The installed targets (the libraries, the C API, the tool, the Python
# module) keep the build type's flags (Release: -O3), so what users link and what the benchmarks measure is
# unchanged.
#
# Why: the test and example units are about three quarters of a clean build's CPU time (each instantiates
# the pipeline for its own system, metric, sampler and filters), and optimisation and code generation are a
# third to three quarters of each. At -O1 the heaviest compile in a third less time than at -O3
# (tests/sequencing/test_control.cpp 78 -> 52 s of CPU; all tests and examples ~170 s less), while a test
# run barely changes: the gtest cases run ~20 % slower (test_sequencing_control 3.3 -> 4.0 s), and they are
# under a third of the summed test time (the rest runs the installed tool, the C API, the Python module and
# builds from the install tree).
# No level enables -ffast-math, and on x86-64 without -march nothing is contracted into FMA: the tests see
# the same arithmetic.
# Only in Release: Debug and the sanitize preset (RelWithDebInfo at -Og) keep their flags. Set
# LASERSEQ_TEST_OPTIMIZATION to "" to build the tests with the build type's flags.
set(LASERSEQ_TEST_OPTIMIZATION "-O1" CACHE STRING
    "Optimisation flag of the tests and examples in Release builds (empty: the build type's, -O3)")

function(laserseq_set_test_optimization target)
  if(LASERSEQ_TEST_OPTIMIZATION AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    # After CMAKE_CXX_FLAGS_RELEASE on the command line: the last -O wins.
    target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:${LASERSEQ_TEST_OPTIMIZATION}>)
  endif()
endfunction()
