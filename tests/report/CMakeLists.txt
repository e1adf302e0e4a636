# The plan report: the library's page (unit tests), and the page in a real browser (headless Chromium).
# (laserseq_add_test's steps, with "report." before every case's name, so that `ctest -R report` runs them.)
add_executable(test_report test_plan_report.cpp)
laserseq_set_test_options(test_report)
target_link_libraries(test_report PRIVATE laserseq::report)
if(LASERSEQ_TEST_PCH)
  target_precompile_headers(test_report REUSE_FROM laserseq_test_pch)
endif()
gtest_discover_tests(test_report TEST_PREFIX "report." DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)

if(TARGET laserseq_tool)
  # Fails (never skips) when Chromium or three.js is missing, saying which; names contain "report".
  add_test(NAME cli_report_plateaus38_browser
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.sh $<TARGET_FILE:laserseq_tool>
                   ${PROJECT_SOURCE_DIR}/examples/plateaus38 ${CMAKE_CURRENT_BINARY_DIR}/browser)
  set_tests_properties(cli_report_plateaus38_browser PROPERTIES TIMEOUT 900 PASS_REGULAR_EXPRESSION "PASS: report"
                       FAIL_REGULAR_EXPRESSION "FAIL:")
endif()
