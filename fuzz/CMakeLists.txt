# libFuzzer harnesses of the readers (LASERSEQ_BUILD_FUZZERS, clang only): scripts/fuzz.sh builds and runs
# them. The library targets are instrumented by laserseq_set_warnings (-fsanitize=fuzzer-no-link,…); the
# harnesses link libFuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LASERSEQ_BUILD_FUZZERS needs clang (libFuzzer): configure with CXX=clang++")
endif()
foreach(target contours cell plan tsplib stl)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE laserseq::collision)
  laserseq_set_warnings(fuzz_${target})
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
