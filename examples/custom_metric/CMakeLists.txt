# An integrator's own reconfiguration metric: satisfies laserseq::cost::CostMetric and passes its checks.
add_executable(example_custom_metric main.cpp)
target_link_libraries(example_custom_metric PRIVATE laserseq::laserseq)
laserseq_set_warnings(example_custom_metric)
