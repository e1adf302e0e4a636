# An integrator's own robot model (a gantry) plugged into the 9-DOF remote laser system.
add_executable(example_custom_robot main.cpp)
target_link_libraries(example_custom_robot PRIVATE laserseq::laserseq)
laserseq_set_warnings(example_custom_robot)
laserseq_set_test_optimization(example_custom_robot)
