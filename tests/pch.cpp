// The unit of laserseq_test_pch (tests/CMakeLists.txt), the target that owns the tests' precompiled header.
