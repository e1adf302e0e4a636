# The inputs the fuzz harnesses found (and a few hostile ones written by hand), replayed through the same
# harness bodies in every test run: tests/fuzz/regressions/<harness>/<file>.
if(NOT TARGET laserseq_collision)
  return()
endif()
laserseq_add_test(test_fuzz_regressions test_fuzz_regressions.cpp)
target_link_libraries(test_fuzz_regressions PRIVATE laserseq::collision)
target_include_directories(test_fuzz_regressions PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
