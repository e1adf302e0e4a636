# A robot with an external axis (an arm on a linear track, 10 joints) planned with collision checking and
# checked, through the library's extension points.
add_executable(example_tracked_robot main.cpp)
target_link_libraries(example_tracked_robot PRIVATE laserseq::planning)
laserseq_set_warnings(example_tracked_robot)
laserseq_set_test_optimization(example_tracked_robot)
if(LASERSEQ_BUILD_TESTS)
  add_test(NAME example_tracked_robot COMMAND example_tracked_robot)
  set_tests_properties(example_tracked_robot PROPERTIES TIMEOUT 600 PASS_REGULAR_EXPRESSION "check: plan OK")
endif()
