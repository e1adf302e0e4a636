# End-to-end checks of the command-line tool: exit codes and what it prints.
if(NOT TARGET laserseq_tool)
  return()
endif()

function(laserseq_add_cli_test name rc regex)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:laserseq_tool>;${ARGN}" -DEXPECT_RC=${rc}
            "-DEXPECT_REGEX=${regex}" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
  set_tests_properties(${name} PROPERTIES TIMEOUT 120)
endfunction()

set(work ${CMAKE_CURRENT_BINARY_DIR})
set(example ${PROJECT_SOURCE_DIR}/examples/gtsp/40d198.gtsp)
laserseq_add_cli_test(cli_gtsp_solves_example 0 "value +10557.*gap 0\\.0000 %"
  gtsp ${example} --optimum 10557 --stop-at-optimum --time-limit 30 --tour ${work}/40d198.tour)
# The tour written above, read back as a warm start: the solver starts at the optimum.
laserseq_add_cli_test(cli_gtsp_warm_start 0 "value +10557"
  gtsp ${example} --warm-start ${work}/40d198.tour --iterations 1)
set_tests_properties(cli_gtsp_warm_start PROPERTIES DEPENDS cli_gtsp_solves_example)
laserseq_add_cli_test(cli_gtsp_malformed_file 1 "truncated\\.gtsp:[0-9]+:"
  gtsp ${CMAKE_CURRENT_SOURCE_DIR}/data/truncated.gtsp)
laserseq_add_cli_test(cli_gtsp_missing_file nonzero "does not exist|not exist"
  gtsp ${work}/no-such-file.gtsp)
laserseq_add_cli_test(cli_gtsp_bad_option nonzero "time-limit|Could not convert|argument"
  gtsp ${example} --time-limit abc)
