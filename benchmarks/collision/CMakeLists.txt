laserseq_add_benchmark(bench_collision bench_collision.cpp)
target_link_libraries(bench_collision PRIVATE laserseq::collision)
target_compile_definitions(bench_collision PRIVATE LASERSEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# A fixed workload (no calibration loop) for instruction counts with callgrind and for comparing builds.
laserseq_add_benchmark_program(collision_driver collision_driver.cpp)
target_link_libraries(collision_driver PRIVATE laserseq::collision)
target_compile_definitions(collision_driver PRIVATE LASERSEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
