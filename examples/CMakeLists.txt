# Each example shows one way of using laserseq; each lives in its own folder.
foreach(example gtsp_custom_cost custom_robot custom_sampler custom_metric embed_plan tracked_robot)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${example}/CMakeLists.txt)
    add_subdirectory(${example})
  endif()
endforeach()
