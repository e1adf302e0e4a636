# laserseq::collision: the FCL collision world. The only target that links FCL; its public headers do not
# include FCL's, so its users need neither FCL's include paths nor its compile time.
laserseq_find_collision_dependencies()

add_library(laserseq_collision
  stl.cpp
  robot.cpp
  world.cpp
  cell_world.cpp
)
add_library(laserseq::collision ALIAS laserseq_collision)
target_link_libraries(laserseq_collision PUBLIC laserseq::laserseq PRIVATE fcl)
set_target_properties(laserseq_collision PROPERTIES EXPORT_NAME collision POSITION_INDEPENDENT_CODE ON)
laserseq_set_warnings(laserseq_collision)
