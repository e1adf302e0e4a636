cmake_minimum_required(VERSION 3.25)
project(laserseq_consumer LANGUAGES CXX)
find_package(laserseq 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE laserseq::laserseq)
# The collision module from the install tree: its FCL dependency is found by laserseqConfig.cmake.
add_executable(consumer_collision collision.cpp)
target_link_libraries(consumer_collision PRIVATE laserseq::collision)
