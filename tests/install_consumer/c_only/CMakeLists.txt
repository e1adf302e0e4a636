# A C program's project against the install tree: find_package(laserseq COMPONENTS c_api) alone, configured
# by run.cmake with every C++ dependency of laserseq disabled (a C or C# user's machine needs none of them).
cmake_minimum_required(VERSION 3.25)
project(laserseq_c_consumer LANGUAGES C)
find_package(laserseq 0.1 REQUIRED COMPONENTS c_api)
if(TARGET laserseq::laserseq)
  message(FATAL_ERROR "find_package(laserseq COMPONENTS c_api) defined the C++ targets")
endif()
add_executable(consumer_c_only ${CMAKE_CURRENT_SOURCE_DIR}/../c_api.c)
set_target_properties(consumer_c_only PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(consumer_c_only PRIVATE laserseq::c_api)
