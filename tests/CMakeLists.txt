include(GoogleTest)

set(LASERSEQ_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "The shared data folder (GTSPLIB instances, robot data) that tests and benchmarks read")

# The compile options of every test executable (and of the precompiled header they share).
function(laserseq_set_test_options target)
  target_link_libraries(${target} PRIVATE laserseq::laserseq GTest::gtest GTest::gtest_main)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${target} PRIVATE LASERSEQ_SHARED_DATA_DIR="${LASERSEQ_SHARED_DATA_DIR}"
                                               LASERSEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  laserseq_set_warnings(${target})
  laserseq_set_test_optimization(${target})
  if(LASERSEQ_SANITIZE)
    # Under the sanitizers every step is 25–45× slower than in Release: the few tests that plan whole parts
    # with collision checks plan smaller ones there (#ifdef LASERSEQ_SANITIZED), the same code paths.
    target_compile_definitions(${target} PRIVATE LASERSEQ_SANITIZED=1)
  endif()
endfunction()

# GoogleTest, Eigen and the standard headers, precompiled once for all the test executables instead of
# parsed in each of their 60 units (~1.1 s of g++ a unit, ~65 s of a clean build's CPU; the header: 6 s).
# Deliberately not laserseq's own headers: g++ instantiates the templates their inline functions use at the
# end of every unit that includes them, precompiled or not, so a header with the laserseq umbrellas would
# add 4-5 s to every small test for the 1-3 s it saves the large ones (and would hide a missing include).
# The tests share their compile options, so one header serves them all (REUSE_FROM). OFF: each unit parses
# its own (for clang tools reading compile_commands.json, which cannot load g++'s precompiled header).
option(LASERSEQ_TEST_PCH "Precompile GoogleTest, Eigen and the standard headers for the tests" ON)
if(LASERSEQ_TEST_PCH)
  add_library(laserseq_test_pch OBJECT pch.cpp)
  laserseq_set_test_options(laserseq_test_pch)
  target_precompile_headers(laserseq_test_pch PRIVATE
    <gtest/gtest.h> <Eigen/Dense> <algorithm> <cmath> <functional> <map> <memory> <optional> <span> <string>
    <vector>)
endif()

# One GoogleTest executable per tested header; every test case is registered with CTest. RUN_SERIAL among the
# sources: its cases run alone (timing tests: a deadline kept within 10 % does not hold beside another test
# planning on both cores).
function(laserseq_add_test name)
  cmake_parse_arguments(ARG "RUN_SERIAL" "" "" ${ARGN})  # ARG_RUN_SERIAL: TRUE or FALSE
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  laserseq_set_test_options(${name})
  if(LASERSEQ_TEST_PCH)
    target_precompile_headers(${name} REUSE_FROM laserseq_test_pch)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600 RUN_SERIAL ${ARG_RUN_SERIAL})
endfunction()

laserseq_add_test(test_core core/test_random.cpp core/test_parallel.cpp)

foreach(module gtsp kinematics geometry io sampling collision cost connectivity sequencing planning report tool fuzz compile_fail)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# The C API from C, and its C# client (tests/c_api, tests/csharp).
add_subdirectory(c_api)
add_subdirectory(csharp)

# The install tree works for a consumer: install into a scratch prefix, then configure, build and run
# a tiny project that does find_package(laserseq) and links laserseq::laserseq and laserseq::collision.
if(NOT LASERSEQ_SANITIZE)
  add_test(NAME install_tree_consumer
    COMMAND ${CMAKE_COMMAND}
      -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/install_consumer
      -DEMBED_SOURCE=${PROJECT_SOURCE_DIR}/examples/embed_plan
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer_work
      -DBUILD_TYPE=$<CONFIG>
      -DWITH_C_API=$<TARGET_EXISTS:laserseq_c>
      -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/run.cmake)
  set_tests_properties(install_tree_consumer PROPERTIES TIMEOUT 600)
endif()
