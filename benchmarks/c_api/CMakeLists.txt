# The C API's overhead: plateaus38 planned through liblaserseq_c.so against the C++ CellPlanning call.
add_executable(bench_c_api bench_c_api.cpp)
target_link_libraries(bench_c_api PRIVATE laserseq::c_api laserseq::planning)
laserseq_set_warnings(bench_c_api)
