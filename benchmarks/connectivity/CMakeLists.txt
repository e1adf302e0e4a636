# The end-to-end table on the reference workpiece; with the collision module when it is built.
laserseq_add_benchmark_program(bench_connectivity bench_connectivity.cpp)
target_compile_definitions(bench_connectivity PRIVATE LASERSEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET laserseq::collision)
  target_link_libraries(bench_connectivity PRIVATE laserseq::collision)
  target_compile_definitions(bench_connectivity PRIVATE LASERSEQ_HAVE_COLLISION=1)
endif()

# Google Benchmark kernels: one contour's build (edges per second).
laserseq_add_benchmark(bench_connectivity_kernels bench_connectivity_kernels.cpp)
target_compile_definitions(bench_connectivity_kernels PRIVATE LASERSEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
