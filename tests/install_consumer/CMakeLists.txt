cmake_minimum_required(VERSION 3.25)
project(laserseq_consumer LANGUAGES CXX)
# The core alone: no component, and nothing of FCL is looked for (run.cmake checks the exported files).
find_package(laserseq 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE laserseq::laserseq)
if(TARGET laserseq::collision OR TARGET laserseq::planning)
  message(FATAL_ERROR "find_package(laserseq) without components defined laserseq::collision or laserseq::planning")
endif()
# The collision module from the install tree: its FCL dependency is found by laserseqConfig.cmake.
find_package(laserseq 0.1 REQUIRED COMPONENTS collision)
add_executable(consumer_collision collision.cpp)
target_link_libraries(consumer_collision PRIVATE laserseq::collision)
# A component the install does not have is an error that names it.
find_package(laserseq 0.1 QUIET COMPONENTS no_such_component)
if(laserseq_FOUND)
  message(FATAL_ERROR "find_package(laserseq COMPONENTS no_such_component) succeeded")
endif()
