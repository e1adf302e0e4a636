# One test executable per header of the collision module; each links laserseq::collision (and so FCL).
foreach(header mesh frames robot world checkers cell_world)
  laserseq_add_test(test_collision_${header} test_${header}.cpp)
  target_link_libraries(test_collision_${header} PRIVATE laserseq::collision)
endforeach()
