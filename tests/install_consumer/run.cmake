# Run by CTest: installs the built laserseq into a scratch prefix and builds two consumers against it (the
# core library, and the collision module with its FCL dependency), and the embedding example.
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
if(NOT BUILD_TYPE)
  set(BUILD_TYPE Release)
endif()
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
endfunction()
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} --config ${BUILD_TYPE})
run(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE} -B ${WORK_DIR}/build -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
    -DCMAKE_PREFIX_PATH=${prefix})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build --config ${BUILD_TYPE})
run(${WORK_DIR}/build/consumer)
run(${WORK_DIR}/build/consumer_collision)
# The embedding example (examples/embed_plan), as CAM software would build it: against the install tree.
if(DEFINED EMBED_SOURCE)
  run(${CMAKE_COMMAND} -S ${EMBED_SOURCE} -B ${WORK_DIR}/embed -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
      -DCMAKE_PREFIX_PATH=${prefix})
  run(${CMAKE_COMMAND} --build ${WORK_DIR}/embed --config ${BUILD_TYPE})
  run(${WORK_DIR}/embed/example_embed_plan)
endif()
message(STATUS "consumer built and ran against the install tree at ${prefix}")
