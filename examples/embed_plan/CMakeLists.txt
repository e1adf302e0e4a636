# How CAM software embeds laserseq: contours and cell built in memory, planned, the plan read back from the
# returned object. Builds inside the laserseq tree, or on its own against an installed laserseq:
#   cmake -S examples/embed_plan -B build-embed -DCMAKE_PREFIX_PATH=<install prefix> && cmake --build build-embed
cmake_minimum_required(VERSION 3.25)
if(NOT TARGET laserseq::laserseq)
  project(laserseq_embed_plan LANGUAGES CXX)
  find_package(laserseq 0.1 REQUIRED COMPONENTS planning)
endif()
add_executable(example_embed_plan main.cpp)
target_link_libraries(example_embed_plan PRIVATE laserseq::planning)
if(COMMAND laserseq_set_warnings)
  laserseq_set_warnings(example_embed_plan)
  laserseq_set_test_optimization(example_embed_plan)
endif()
if(LASERSEQ_BUILD_TESTS)
  add_test(NAME example_embed_plan COMMAND example_embed_plan)
  set_tests_properties(example_embed_plan PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "plan ok")
endif()
