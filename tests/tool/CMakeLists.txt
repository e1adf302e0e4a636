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

# The same, run in the working directory `workdir`.
function(laserseq_add_cli_test_in workdir name rc regex)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:laserseq_tool>;${ARGN}" -DEXPECT_RC=${rc}
            "-DEXPECT_REGEX=${regex}" -DWORKDIR=${workdir} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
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
laserseq_set_test_optimization(check_fixture_writer)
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
# A changed cell file is an error (the plan was not made for it); --allow-changed-files makes it a warning
# and checks against the file as it is now.
laserseq_add_check_test(cli_check_stale_digest 2
  "error: .*cell\\.json has changed since the plan was made .*plan_stale_digest\\.json records.*--allow-changed-files"
  ${checkdir}/plan_stale_digest.json)
laserseq_add_check_test(cli_check_stale_digest_allowed 0 "plan OK.*warning: .*cell\\.json has changed since the plan was made"
  ${checkdir}/plan_stale_digest.json --allow-changed-files)
# A plan that processes nothing fails unless --allow-empty says that is expected.
laserseq_add_check_test(cli_check_empty_plan 1 "plan FAILED: it processes no contour \\(5 skipped\\).*--allow-empty"
  ${checkdir}/plan_empty.json)
laserseq_add_check_test(cli_check_empty_plan_allowed 0 "plan OK" ${checkdir}/plan_empty.json --allow-empty)
# Paths relative to the plan, whatever the working directory: run from a folder holding garbage files named
# like the plan's cell and contour files.
laserseq_add_cli_test_in(${work}/hostile/decoy/a/b cli_check_paths_relative_to_plan 0 "plan OK"
  check ../../../../check/plan.json)
set_tests_properties(cli_check_paths_relative_to_plan PROPERTIES FIXTURES_REQUIRED "check_files;hostile_files")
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
  plan --contours ${sheet}/contours.json --cell ${sheet}/cell.json ${small} --refine 0 --out ${plandir}/sheet-plan.json
  --svg ${plandir}/sheet-plan.svg --export-gtsp ${plandir}/sheet.gtsp --write-tour ${plandir}/sheet.tour)
set_tests_properties(cli_plan_sheet PROPERTIES FIXTURES_SETUP plan_files TIMEOUT 300)
laserseq_add_cli_test(cli_plan_checked_by_check 0 "plan OK"
  check ${plandir}/sheet-plan.json --contours ${sheet}/contours.json)
laserseq_add_cli_test(cli_plan_import_tour 0 "check: plan OK"
  plan --contours ${sheet}/contours.json --cell ${sheet}/cell.json ${small} --import-tour ${plandir}/sheet.tour
  --out ${plandir}/sheet-plan-imported.json --svg ${plandir}/sheet-plan-imported.svg)
# With the refinement (step 4c, on by default) the tour is one of the refined E-GTSP, which its NAME says:
# decoding it with the prepared instance is refused, not misread.
laserseq_add_cli_test(cli_plan_refined_tour 0 "refinement +[12] rounds? \\([12] kept\\).*check: plan OK"
  plan --contours ${sheet}/contours.json --cell ${sheet}/cell.json ${small_sizes} --seed 3
  --write-tour ${plandir}/sheet-refined.tour)
set_tests_properties(cli_plan_refined_tour PROPERTIES FIXTURES_SETUP refined_tour TIMEOUT 300)
laserseq_add_cli_test(cli_plan_import_refined_tour 1 "sheet-refined\\.tour: the tour is of another E-GTSP"
  plan --contours ${sheet}/contours.json --cell ${sheet}/cell.json ${small_sizes} --seed 3
  --import-tour ${plandir}/sheet-refined.tour)
set_tests_properties(cli_plan_import_refined_tour PROPERTIES FIXTURES_REQUIRED refined_tour TIMEOUT 300)
# Step 4b, the entry points chosen again (jointly, the default): its summary line, and a plan that the checker passes (the spot on
# the contours from the entry points the plan says).
laserseq_add_cli_test(cli_plan_entry_choice 0 "entry points +1 round \\(1 kept\\), [0-9]+ contour trials, joint: [0-9]+ entry points in its last E-GTSP.*check: plan OK"
  plan --contours ${sheet}/contours.json --cell ${sheet}/cell.json ${small_sizes} --seed 3 --refine 0
  --entry-rounds 1 --entry-alternatives 4 --out ${plandir}/sheet-entry-plan.json --svg ${plandir}/sheet-entry-plan.svg)
set_tests_properties(cli_plan_entry_choice PROPERTIES TIMEOUT 300)
laserseq_add_cli_test(cli_plan_entry_ladders_shared 0 "joint: [0-9]+ entry points in its last E-GTSP \\([0-9]+ shared pieces\\).*check: plan OK"
  plan --contours ${sheet}/contours.json --cell ${sheet}/cell.json ${small_sizes} --seed 3 --refine 0
  --entry-rounds 1 --entry-alternatives 4 --entry-ladders shared --out ${plandir}/sheet-shared-plan.json)
set_tests_properties(cli_plan_entry_ladders_shared PROPERTIES TIMEOUT 300)
# Several runs pooled: the summary lists the runs and the pool, and the plan passes the checker; --pool
# without several runs is refused.
laserseq_add_cli_test(cli_plan_runs_pooled 0 "runs +2, the plan is .*objective per run: [0-9.]+ [0-9.]+ \\| pool [0-9.]+.*check: plan OK"
  plan --contours ${sheet}/contours.json --cell ${sheet}/cell.json ${small_sizes} --seed 3 --refine 1 --runs 2 --pool
  --out ${plandir}/sheet-pooled-plan.json)
set_tests_properties(cli_plan_runs_pooled PROPERTIES TIMEOUT 300)
laserseq_add_cli_test(cli_plan_pool_one_run 1 "--pool needs --runs of at least 2"
  plan --contours ${sheet}/contours.json --cell ${sheet}/cell.json --pool)
laserseq_add_cli_test(cli_plan_entry_choice_bad 1 "--entry-alternatives: Value 65 not in range"
  plan --contours ${sheet}/contours.json --cell ${sheet}/cell.json --entry-alternatives 65)
laserseq_add_cli_test(cli_plan_entry_mode_bad 1 "--entry-mode: both not in \\{joint,greedy\\}"
  plan --contours ${sheet}/contours.json --cell ${sheet}/cell.json --entry-mode both)
laserseq_add_cli_test(cli_plan_entry_ladders_bad 1 "--entry-ladders: some not in \\{shared,own\\}"
  plan --contours ${sheet}/contours.json --cell ${sheet}/cell.json --entry-ladders some)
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
laserseq_add_cli_test(cli_plan_bad_option 1 "--samples: Value 0 not in range 1 to 10000"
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
# The draw budget per point: fewer than --samples, or outside 1 … 10⁷, is refused before any work.
laserseq_add_cli_test(cli_plan_max_draws_below_samples 1 "--max-draws \\(50\\) must be at least --samples \\(100\\)"
  plan --samples 100 --max-draws 50)
laserseq_add_cli_test(cli_plan_max_draws_out_of_range 1 "--max-draws.*not in range"
  plan --max-draws 20000000)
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
# passing `check --collision`, and a corrupted copy (a move bent through the cell) failing it.
add_executable(bend_plan bend_plan.cpp)
target_link_libraries(bend_plan PRIVATE laserseq::laserseq)
laserseq_set_warnings(bend_plan)
laserseq_set_test_optimization(bend_plan)
add_test(NAME cli_plan_hard_parts_collision
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hard_parts.sh $<TARGET_FILE:laserseq_tool> $<TARGET_FILE:bend_plan>
                 ${work}/hard)
set_tests_properties(cli_plan_hard_parts_collision PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "PASS: hard parts")

# Hostile input (issue 18): every file kind, every option, exit codes 0/1/2 and a message naming the file
# and the place. hostile_inputs_writer.cpp describes the files.
add_executable(hostile_inputs_writer hostile_inputs_writer.cpp)
target_link_libraries(hostile_inputs_writer PRIVATE laserseq::collision)
target_compile_definitions(hostile_inputs_writer PRIVATE LASERSEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
laserseq_set_warnings(hostile_inputs_writer)
laserseq_set_test_optimization(hostile_inputs_writer)
set(hostile ${work}/hostile)
add_test(NAME cli_hostile_fixture COMMAND hostile_inputs_writer ${hostile} ${LASERSEQ_SHARED_DATA_DIR})
set_tests_properties(cli_hostile_fixture PROPERTIES FIXTURES_SETUP hostile_files TIMEOUT 120)
function(laserseq_add_hostile_test name rc regex)
  laserseq_add_cli_test(${name} ${rc} "${regex}" ${ARGN})
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED hostile_files)
endfunction()
set(tiny --samples 10 --samples-per-layer 10 --entry-candidates 8 --iterations 10 --seed 1 -q --out "" --svg "")
set(circle --contours ${hostile}/contours.json)
# The hostile files' baseline: the circle in the sheet cell plans and passes.
laserseq_add_hostile_test(cli_hostile_baseline 0 "check: plan OK" plan ${circle} --cell ${hostile}/cell.json ${tiny})
# Cell joint limits of ±1e308°: refused at once, naming the file and the JSON path.
laserseq_add_hostile_test(cli_hostile_huge_joint_limits 1
  "huge_limits_cell\\.json: robot\\.joint_limits\\.lower_deg\\[0\\]: a joint limit must lie within ±3600°"
  plan ${circle} --cell ${hostile}/huge_limits_cell.json ${tiny})
# A FIFO nobody writes to, /dev/zero and a directory as the cell or contour file: refused without reading.
laserseq_add_hostile_test(cli_hostile_cell_fifo 1 "fifo\\.json: is a FIFO \\(named pipe\\), expected a cell file"
  plan ${circle} --cell ${hostile}/fifo.json ${tiny})
laserseq_add_hostile_test(cli_hostile_contours_fifo 1 "fifo\\.json: is a FIFO \\(named pipe\\), expected a contour file"
  plan --contours ${hostile}/fifo.json --cell ${hostile}/cell.json ${tiny})
laserseq_add_hostile_test(cli_hostile_contours_dev_zero 1 "/dev/zero: is a character device, expected a contour file"
  plan --contours /dev/zero --cell ${hostile}/cell.json ${tiny})
laserseq_add_hostile_test(cli_hostile_cell_dev_zero 1 "/dev/zero: is a character device, expected a cell file"
  plan ${circle} --cell /dev/zero ${tiny})
laserseq_add_hostile_test(cli_hostile_cell_directory 1 "--cell: .*(directory|Directory)"
  plan ${circle} --cell ${hostile}/meshdir ${tiny})
laserseq_add_hostile_test(cli_check_plan_fifo 2 "fifo\\.json: is a FIFO \\(named pipe\\), expected a plan file"
  check ${hostile}/fifo.json)
laserseq_add_hostile_test(cli_check_cell_dev_zero 2 "/dev/zero: is a character device, expected a cell file"
  check ${checkdir}/plan.json --cell /dev/zero)
set_tests_properties(cli_check_cell_dev_zero PROPERTIES FIXTURES_REQUIRED "check_files;hostile_files")
# Obstacle meshes: a directory, a FIFO, a triangle of ±1e200 mm are errors naming the file; zero-area
# facets are dropped with a warning (printed by the tool).
laserseq_add_hostile_test(cli_hostile_mesh_directory 1 "meshdir: is a directory, expected a STL file"
  plan ${circle} --cell ${hostile}/obstacle_dir_cell.json ${tiny})
laserseq_add_hostile_test(cli_hostile_mesh_fifo 1 "fifo\\.stl: is a FIFO \\(named pipe\\), expected a STL file"
  plan ${circle} --cell ${hostile}/obstacle_fifo_cell.json ${tiny})
laserseq_add_hostile_test(cli_hostile_mesh_huge 1
  "huge\\.stl: triangle 0 \\(0-based\\) has a coordinate of -1e\\+197 m, beyond ±100 m.*unit"
  plan ${circle} --cell ${hostile}/obstacle_huge_cell.json ${tiny})
laserseq_add_hostile_test(cli_hostile_mesh_degenerate 0
  "check: plan OK.*warning: .*degenerate\\.stl: 2 of 6 facets have zero area and were dropped \\(the first: triangle 4"
  plan ${circle} --cell ${hostile}/obstacle_degenerate_cell.json ${tiny})
# Robot link meshes in metres declared as mm: a robot 1000× too small is refused.
laserseq_add_hostile_test(cli_hostile_robot_meshes_unit 1
  "collision: the robot's link meshes span at most 0\\.00[0-9]+ m, for an arm \\(c2 \\+ c3\\) of 2\\.15 m: is their unit right"
  plan ${circle} --cell ${hostile}/robot_mm_cell.json ${tiny})
# Nothing reachable: reported after a few thousand draws per point, not the whole budget.
laserseq_add_hostile_test(cli_hostile_unreachable_fast 2 "unreachable contour: contour \"c\": no valid configuration at its entry point \\(entry set\\) in 4096 draws \\(no IK: 4096"
  plan ${circle} --cell ${hostile}/unreachable_cell.json ${tiny})
set_tests_properties(cli_hostile_unreachable_fast PROPERTIES TIMEOUT 60)
# A fixed rotation ([30, 30]) on an open contour: its ends serve both directions, and reversed Z_R is 210°.
# Said after a few thousand draws, with that reason, not after the whole budget.
laserseq_add_hostile_test(cli_hostile_fixed_rotation 2
  "unreachable.*\"l\": no valid configuration at its first end \\(A\\) in 4096 draws.*fail the limits of the other direction"
  plan --contours ${hostile}/rotation_fixed.json --cell ${hostile}/cell.json ${tiny})
set_tests_properties(cli_hostile_fixed_rotation PROPERTIES TIMEOUT 60)
# 10⁶ points 1.3 µm apart: refused with the reason, before any planning.
laserseq_add_hostile_test(cli_hostile_dense_contour 1
  "dense_circle\\.json: contour \"dense\": its 1000000 points are 1\\.25[0-9]* µm apart on average.*--resolution"
  plan --contours ${hostile}/dense_circle.json --cell ${hostile}/cell.json ${tiny})
set_tests_properties(cli_hostile_dense_contour PROPERTIES TIMEOUT 60)
# A normal of [1e308, 1e308, 1e308] is a direction (drawn fine); a coordinate of 1e300 is refused.
laserseq_add_hostile_test(cli_hostile_huge_normal 0 "drew 1 contours" draw --contours ${hostile}/huge_normal.json
  --svg ${hostile}/huge_normal.svg)
laserseq_add_hostile_test(cli_hostile_huge_coordinate 1
  "huge_coordinate\\.json: contours\\[0\\]\\.points\\[0\\]\\[0\\]: must lie within ±100000 mm"
  draw --contours ${hostile}/huge_coordinate.json --svg ${hostile}/huge_coordinate.svg)
# GTSPLIB: a DIMENSION the file is far too short for; weights of 1e308 and −7.
laserseq_add_hostile_test(cli_hostile_gtsp_huge_dimension 1
  "huge_dimension\\.gtsp:3: DIMENSION 1000000 cannot be right" gtsp ${hostile}/huge_dimension.gtsp)
laserseq_add_hostile_test(cli_hostile_gtsp_huge_weight 1
  "huge_weight\\.gtsp:9: EDGE_WEIGHT_SECTION: the weight of 2 -> 3 is 1e\\+308" gtsp ${hostile}/huge_weight.gtsp)
laserseq_add_hostile_test(cli_hostile_gtsp_negative_weight 1
  "negative_weight\\.gtsp:9: EDGE_WEIGHT_SECTION: the weight of 2 -> 3 is -7" gtsp ${hostile}/negative_weight.gtsp)
# Options: out of range or malformed values exit with the tool's codes, not CLI11's (104, 105, …).
laserseq_add_cli_test(cli_plan_samples_too_many 1 "--samples: Value 100000 not in range"
  plan --contours ${sheet}/contours.json --cell ${sheet}/cell.json --samples 100000)
laserseq_add_cli_test(cli_plan_threads_negative 1 "--threads" plan --threads -1)
laserseq_add_cli_test(cli_plan_resolution_tiny 1 "--resolution: Value 1e-9 not in range" plan --resolution 1e-9)
laserseq_add_cli_test(cli_draw_missing_contours 1 "--contours is required" draw --svg ${work}/x.svg)
laserseq_add_cli_test(cli_check_unknown_option 2 "--no-such-option" check ${example} --no-such-option)
laserseq_add_cli_test(cli_no_subcommand 1 "subcommand")
laserseq_add_cli_test(cli_help 0 "Usage" --help)
laserseq_add_cli_test(cli_gtsp_time_limit_zero 1 "--time-limit 0 \\(none\\) needs --iterations"
  gtsp ${example} --time-limit 0)
laserseq_add_cli_test(cli_gtsp_time_limit_negative 1 "--time-limit must be >= 0" gtsp ${example} --time-limit -5)
laserseq_add_cli_test(cli_gtsp_time_limit_zero_iterations 0 "value" gtsp ${example} --time-limit 0 --iterations 2)
# Paths relative to the cell file, whatever the working directory: from decoy/a/b, which holds garbage files
# named like the cell's obstacle mesh and contour file, the plan uses rel/'s (and its robot mesh folder).
laserseq_add_cli_test_in(${hostile}/decoy/a/b cli_plan_paths_relative_to_cell 0 "check: plan OK"
  plan --contours ../../../rel/contours.json --cell ../../../rel/cell.json ${tiny})
set_tests_properties(cli_plan_paths_relative_to_cell PROPERTIES FIXTURES_REQUIRED hostile_files TIMEOUT 300)

# laserseq report (tests/report has the browser test): the checker fixture's plan, its cell embedded and its
# contours given, as a page; without a contour file it names what to give; a missing plan is an error.
laserseq_add_cli_test(cli_report_fixture_plan 0 "check: plan OK.*wrote .*fixture-report\\.html \\([0-9.]+ MB, 4 tasks"
  report ${checkdir}/plan_embedded.json --contours ${checkdir}/contours.json --out ${work}/fixture-report.html)
laserseq_add_cli_test(cli_report_needs_contours 1 "records no contour file \\(give --contours FILE\\)"
  report ${checkdir}/plan_embedded.json --out ${work}/no-report.html)
set_tests_properties(cli_report_fixture_plan cli_report_needs_contours PROPERTIES FIXTURES_REQUIRED check_files)
laserseq_add_cli_test(cli_report_missing_plan 1 "no-such-plan\\.json" report ${work}/no-such-plan.json)
# laserseq export: plateaus38 planned at reduced sizes, exported (CSV at 4 and 12 ms, joint trajectory, KRL),
# the exports passing `laserseq check`, and corrupted CSVs failing it naming the cycle (export.sh).
add_test(NAME cli_export_program COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/export.sh $<TARGET_FILE:laserseq_tool> ${work}/export)
set_tests_properties(cli_export_program PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "PASS: export")

# Acceleration limits from the tool: make-workpiece writes them into the cell, plan adds them to a cell that
# has none; either way the E-GTSP minimises the synchronised move time (speed-only: the per-joint time).
set(acc ${work}/accelerations)
set(acc_plan --samples 20 --samples-per-layer 20 --entry-candidates 10 --threads 2 -q)
laserseq_add_cli_test(cli_make_workpiece_accelerations 0 "wrote .*sheet/cell.json"
  make-workpiece sheet --accelerations --out ${acc}/sheet)
laserseq_add_cli_test(cli_plan_cell_with_accelerations 0 "objective \\(synchronised trapezoidal time\\).*plan OK"
  plan --contours ${acc}/sheet/contours.json --cell ${acc}/sheet/cell.json ${acc_plan} --out ${acc}/a.json --svg ${acc}/a.svg)
set_tests_properties(cli_plan_cell_with_accelerations PROPERTIES DEPENDS cli_make_workpiece_accelerations)
laserseq_add_cli_test(cli_plan_adds_accelerations 0 "objective \\(synchronised trapezoidal time\\).*plan OK"
  plan --contours ${sheet}/contours.json --cell ${sheet}/cell.json --accelerations ${acc_plan} --out ${acc}/b.json --svg ${acc}/b.svg)
laserseq_add_cli_test(cli_plan_speed_only_by_default 0 "objective \\(per-joint time\\).*plan OK"
  plan --contours ${sheet}/contours.json --cell ${sheet}/cell.json ${acc_plan} --out ${acc}/c.json --svg ${acc}/c.svg)
