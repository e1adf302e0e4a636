# An integrator's own redundancy sampler policy: in the configuration sampler, then through the whole
# pipeline with a cell's checks (so it links the planning module).
add_executable(example_custom_sampler main.cpp)
target_link_libraries(example_custom_sampler PRIVATE laserseq::planning)
laserseq_set_warnings(example_custom_sampler)
laserseq_set_test_optimization(example_custom_sampler)
if(LASERSEQ_BUILD_TESTS)
  add_test(NAME example_custom_sampler COMMAND example_custom_sampler)
  set_tests_properties(example_custom_sampler PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "check: plan OK")
endif()
