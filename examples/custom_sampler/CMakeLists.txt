# An integrator's own redundancy sampler policy plugged into the configuration sampler.
add_executable(example_custom_sampler main.cpp)
target_link_libraries(example_custom_sampler PRIVATE laserseq::laserseq)
laserseq_set_warnings(example_custom_sampler)
