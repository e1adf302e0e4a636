set(LASERSEQ_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "The shared data folder (GTSPLIB instances, robot data) that tests and benchmarks read")

# A Google Benchmark kernel program.
function(laserseq_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE laserseq::laserseq benchmark::benchmark benchmark::benchmark_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks)
  target_compile_definitions(${name} PRIVATE LASERSEQ_SHARED_DATA_DIR="${LASERSEQ_SHARED_DATA_DIR}")
  laserseq_set_warnings(${name})
endfunction()

# An end-to-end program that prints a table.
function(laserseq_add_benchmark_program name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE laserseq::laserseq)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks)
  target_compile_definitions(${name} PRIVATE LASERSEQ_SHARED_DATA_DIR="${LASERSEQ_SHARED_DATA_DIR}")
  laserseq_set_warnings(${name})
endfunction()

foreach(module gtsp kinematics sampling cost collision connectivity sequencing)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# The C API against the C++ call (benchmarks/c_api).
if(TARGET laserseq_c)
  add_subdirectory(c_api)
endif()
