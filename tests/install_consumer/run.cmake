# Run by CTest: installs the built laserseq into a scratch prefix and builds three consumers against it (the
# core library, the collision module with its FCL dependency, the planning module), and the embedding example.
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
# The core's export names nothing of FCL or libccd: a user of the core without collision needs neither.
file(GLOB core_targets ${prefix}/lib*/cmake/laserseq/laserseqTargets*.cmake)
foreach(f ${core_targets})
  file(READ ${f} text)
  if(text MATCHES "fcl|ccd")
    message(FATAL_ERROR "${f} refers to FCL or libccd: the core must not need them")
  endif()
endforeach()
if(NOT DEFINED WITH_C_API)
  set(WITH_C_API 0)
endif()
run(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE} -B ${WORK_DIR}/build -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
    -DCMAKE_PREFIX_PATH=${prefix} -DWITH_C_API=${WITH_C_API})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build --config ${BUILD_TYPE})
run(${WORK_DIR}/build/consumer)
run(${WORK_DIR}/build/consumer_collision)
run(${WORK_DIR}/build/consumer_planning)
if(WITH_C_API)
  run(${WORK_DIR}/build/consumer_c)
  # C alone, with none of laserseq's C++ dependencies to be found.
  run(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE}/c_only -B ${WORK_DIR}/c_only -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
      -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_DISABLE_FIND_PACKAGE_Eigen3=ON -DCMAKE_DISABLE_FIND_PACKAGE_NLopt=ON
      -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON -DCMAKE_DISABLE_FIND_PACKAGE_urdfdom=ON)
  run(${CMAKE_COMMAND} --build ${WORK_DIR}/c_only --config ${BUILD_TYPE})
  run(${WORK_DIR}/c_only/consumer_c_only)
endif()
# The embedding example (examples/embed_plan), as CAM software would build it: against the install tree.
if(DEFINED EMBED_SOURCE)
  run(${CMAKE_COMMAND} -S ${EMBED_SOURCE} -B ${WORK_DIR}/embed -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
      -DCMAKE_PREFIX_PATH=${prefix})
  run(${CMAKE_COMMAND} --build ${WORK_DIR}/embed --config ${BUILD_TYPE})
  run(${WORK_DIR}/embed/example_embed_plan)
endif()
message(STATUS "consumer built and ran against the install tree at ${prefix}")
