# Compile-failure tests: a metric, a robot model and a sampling policy that miss a requirement must be
# rejected by the concept that states it, named in the first lines of the compiler's output (not deep inside
# the pipeline); a control case with the same includes and flags must compile. Each runs the compiler on one
# file with -fsyntax-only (seconds).
get_target_property(_eigen_includes Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
set(_includes ${PROJECT_SOURCE_DIR}/include ${_eigen_includes})
function(laserseq_add_compile_test name file concept)
  if(LASERSEQ_SANITIZE)
    return()  # the compiler's diagnostics, the same in every build: tested in the others
  endif()
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} "-DINCLUDES=${_includes}"
            -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/${file} -DCONCEPT=${concept}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/compile.cmake)
  set_tests_properties(${name} PROPERTIES TIMEOUT 300)
endfunction()
laserseq_add_compile_test(compile_fail_metric_not_const metric_wrong_signature.cpp PlanMetric)
laserseq_add_compile_test(compile_fail_robot_without_inverse robot_without_inverse.cpp RobotModel)
laserseq_add_compile_test(compile_fail_sampler_without_seed sampler_without_seed.cpp PlanSampler)
laserseq_add_compile_test(compile_ok_control compiles.cpp "")
