laserseq_add_benchmark(bench_collision bench_collision.cpp)
target_link_libraries(bench_collision PRIVATE laserseq::collision)
target_compile_definitions(bench_collision PRIVATE LASERSEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
