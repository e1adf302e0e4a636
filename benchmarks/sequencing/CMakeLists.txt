# End to end: the planning pipeline on the reference workpiece at the paper's sizes, and a dense variant.
laserseq_add_benchmark_program(bench_plan bench_plan.cpp)
target_link_libraries(bench_plan PRIVATE laserseq::planning)
