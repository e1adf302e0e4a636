# An integrator's own reconfiguration metric: satisfies laserseq::cost::CostMetric, passes its checks, and
# plans a cell through the pipeline with every check of the cell (so it links the planning module).
add_executable(example_custom_metric main.cpp)
target_link_libraries(example_custom_metric PRIVATE laserseq::planning)
laserseq_set_warnings(example_custom_metric)
laserseq_set_test_optimization(example_custom_metric)
if(LASERSEQ_BUILD_TESTS)
  add_test(NAME example_custom_metric COMMAND example_custom_metric)
  set_tests_properties(example_custom_metric PROPERTIES TIMEOUT 300
    PASS_REGULAR_EXPRESSION "objective \\(main-axis surcharge\\).*check: plan OK")
endif()
