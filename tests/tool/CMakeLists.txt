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

# laserseq check: the plan checker's fixture (check_fixture.hpp) written as files by a setup test, then
# checked through the tool.
add_executable(check_fixture_writer check_fixture_writer.cpp)
target_link_libraries(check_fixture_writer PRIVATE laserseq::laserseq)
target_include_directories(check_fixture_writer PRIVATE ${PROJECT_SOURCE_DIR}/tests)
laserseq_set_warnings(check_fixture_writer)
set(checkdir ${work}/check)
add_test(NAME cli_check_fixture COMMAND check_fixture_writer ${checkdir})
set_tests_properties(cli_check_fixture PROPERTIES FIXTURES_SETUP check_files TIMEOUT 120)

function(laserseq_add_check_test name rc regex)
  laserseq_add_cli_test(${name} ${rc} "${regex}" check ${ARGN})
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED check_files)
endfunction()
# The recorded cell and contour files, found relative to the plan.
laserseq_add_check_test(cli_check_valid_plan 0 "plan OK.*4 processed, 1 skipped.*blocked: no collision-free"
  ${checkdir}/plan.json)
# The embedded cell; the contours given.
laserseq_add_check_test(cli_check_embedded_cell 0 "cell +embedded in the plan.*plan OK"
  ${checkdir}/plan_embedded.json --contours ${checkdir}/contours.json)
# A changed cell file is a warning (the check itself uses the file as it is now).
laserseq_add_check_test(cli_check_stale_digest 0 "plan OK.*warning: .*cell\\.json has changed since the plan was made"
  ${checkdir}/plan_stale_digest.json)
laserseq_add_check_test(cli_check_off_contour 1
  "plan FAILED.*\\[off contour\\] task 1 \\(contour \"rect\"\\), sample 20: the focus is [0-9.e-]+ m from the contour"
  ${checkdir}/plan_off_contour.json)
laserseq_add_check_test(cli_check_missing_contour 1 "\\[missing contour\\] contour \"line\" is neither processed nor skipped"
  ${checkdir}/plan_missing_contour.json)
# A tighter tolerance than the fixture's accuracy allows nothing, one far looser forgives the 2 mm.
laserseq_add_check_test(cli_check_loose_tolerance 0 "plan OK"
  ${checkdir}/plan_off_contour.json --position-tolerance 0.01 --max-gap 0.01 --time-tolerance 0.5)
# Input that cannot be checked exits with 2: a missing file, no contour file known, a file of the wrong kind.
laserseq_add_check_test(cli_check_missing_file 2 "no-such-plan\\.json: the plan file does not exist"
  ${checkdir}/no-such-plan.json)
laserseq_add_check_test(cli_check_missing_cell 2 "no-such-cell\\.json: the cell file does not exist"
  ${checkdir}/plan.json --cell ${checkdir}/no-such-cell.json)
laserseq_add_check_test(cli_check_no_contours 2 "records no contour file.*--contours"
  ${checkdir}/plan_embedded.json)
laserseq_add_check_test(cli_check_wrong_file_kind 2 "laserseq: error: .*contours\\.json.*format"
  ${checkdir}/plan.json --cell ${checkdir}/contours.json)
laserseq_add_check_test(cli_check_bad_option 2 "max_gap must be finite and > 0"
  ${checkdir}/plan.json --max-gap 0)

# laserseq plan: the sheet example with small sizes, then its plan checked by `laserseq check`; the E-GTSP
# exported with the tour, and the tour decoded back into a plan that passes (tests/sequencing/test_planner.cpp
# checks that it is the same plan); bad input.
set(sheet ${PROJECT_SOURCE_DIR}/examples/sheet)
set(plandir ${work}/plan)
file(MAKE_DIRECTORY ${plandir})
set(small_sizes --samples 40 --samples-per-layer 30 --entry-candidates 24 --time-limit inf --iterations 30 -q)
set(small ${small_sizes} --seed 3)
laserseq_add_cli_test(cli_plan_sheet 0 "check: plan OK.*wrote .*sheet-plan\\.json and .*sheet-plan\\.svg"
  plan --contours ${sheet}/contours.json --cell ${sheet}/cell.json ${small} --out ${plandir}/sheet-plan.json
  --svg ${plandir}/sheet-plan.svg --export-gtsp ${plandir}/sheet.gtsp --write-tour ${plandir}/sheet.tour)
set_tests_properties(cli_plan_sheet PROPERTIES FIXTURES_SETUP plan_files TIMEOUT 300)
laserseq_add_cli_test(cli_plan_checked_by_check 0 "plan OK"
  check ${plandir}/sheet-plan.json --contours ${sheet}/contours.json)
laserseq_add_cli_test(cli_plan_import_tour 0 "check: plan OK"
  plan --contours ${sheet}/contours.json --cell ${sheet}/cell.json ${small} --import-tour ${plandir}/sheet.tour
  --out ${plandir}/sheet-plan-imported.json --svg ${plandir}/sheet-plan-imported.svg)
# The tour of seed 3 imported into a run of seed 4: its NAME carries the other instance's identity.
laserseq_add_cli_test(cli_plan_import_tour_other_instance 1 "sheet\\.tour: the tour is of another E-GTSP"
  plan --contours ${sheet}/contours.json --cell ${sheet}/cell.json ${small_sizes} --seed 4
  --import-tour ${plandir}/sheet.tour)
set_tests_properties(cli_plan_checked_by_check cli_plan_import_tour cli_plan_import_tour_other_instance PROPERTIES
                     FIXTURES_REQUIRED plan_files TIMEOUT 300)
laserseq_add_cli_test(cli_plan_missing_file nonzero "does not exist|not exist"
  plan --contours ${work}/no-such-file.json --cell ${sheet}/cell.json)
laserseq_add_cli_test(cli_plan_contours_without_cell 1 "both --contours and --cell"
  plan --contours ${sheet}/contours.json)
laserseq_add_cli_test(cli_plan_bad_option 1 "samples_per_point must be at least 1"
  plan --contours ${sheet}/contours.json --cell ${sheet}/cell.json --samples 0)
# With no --contours/--cell: the built-in reference workpiece (plateaus38), at reduced sizes.
laserseq_add_cli_test(cli_plan_builtin_reference 0 "check: plan OK.*planning 38 contours of the built-in reference"
  plan --samples 20 --samples-per-layer 20 --entry-candidates 10 --time-limit 1 --out ${plandir}/reference.json
  --svg ${plandir}/reference.svg)
set_tests_properties(cli_plan_builtin_reference PROPERTIES TIMEOUT 300)

# Bounded time and cancellation from the command line: --deadline bounds the whole run (the built-in
# reference workpiece at default sizes takes longer than 0.5 s: an incomplete plan, exit 2); SIGINT and
# SIGTERM end it cleanly with exit code 130.
laserseq_add_cli_test(cli_plan_deadline 2 "deadline of 0\\.5 s passed during the [a-z -]+ step"
  plan --deadline 0.5 --out ${plandir}/deadline.json)
# SIGINT after 1 s (usually before any contour's connectivity is complete: no plan), SIGTERM after 2.5 s
# (usually a partial plan); the script accepts either outcome and checks what each must say.
foreach(sig_delay INT:1 TERM:2.5)
  string(REPLACE ":" ";" sd ${sig_delay})
  list(GET sd 0 sig)
  list(GET sd 1 delay)
  add_test(NAME cli_plan_sig${sig}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interrupt.sh $<TARGET_FILE:laserseq_tool> ${plandir} ${sig} ${delay})
  set_tests_properties(cli_plan_sig${sig} PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "PASS: SIG${sig}")
endforeach()

# Hard parts: the box part with walls and a clamp planned with the unreachable contours skipped, its plan
# passing `check --collision`, and a corrupted copy (a move through the table) failing it.
add_test(NAME cli_plan_hard_parts_collision
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hard_parts.sh $<TARGET_FILE:laserseq_tool> ${work}/hard)
set_tests_properties(cli_plan_hard_parts_collision PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "PASS: hard parts")
