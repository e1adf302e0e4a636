# The compiled part of the sequencing module: the independent plan checker (check_plan).
target_sources(laserseq PRIVATE check.cpp)
