laserseq_add_benchmark(bench_sampling bench_sampling.cpp)
target_compile_definitions(bench_sampling PRIVATE LASERSEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
