# The C# client of the C API (bindings/csharp), compiled with Mono's mcs and run with mono: csharp.build
# compiles it (a fixture of the others), csharp.self_test runs the bindings' own checks, and
# csharp.metrics_match_tool plans plateaus38 with seed 1 through C# and through `laserseq plan` and
# requires the same metrics and order. Only with mcs and mono (Debian: mono-mcs, mono-runtime; scripts/deps.sh
# --tests), and not under the sanitizers (mono does not load the ASan runtime).
if(NOT TARGET laserseq_c OR LASERSEQ_SANITIZE)
  return()
endif()
find_program(LASERSEQ_MCS mcs DOC "Mono's C# compiler, for the C# client's tests")
find_program(LASERSEQ_MONO mono DOC "The Mono runtime, for the C# client's tests")
if(NOT LASERSEQ_MCS OR NOT LASERSEQ_MONO)
  message(STATUS "mcs or mono not found (Debian: mono-mcs): the csharp tests are not registered")
  return()
endif()
set(csharp_source ${PROJECT_SOURCE_DIR}/bindings/csharp)
set(csharp_exe ${CMAKE_CURRENT_BINARY_DIR}/laserseq_csharp.exe)
add_test(NAME csharp.build
  COMMAND ${LASERSEQ_MCS} -warnaserror+ -out:${csharp_exe} ${csharp_source}/Laserseq.cs ${csharp_source}/Program.cs)
set_tests_properties(csharp.build PROPERTIES FIXTURES_SETUP csharp_exe TIMEOUT 120)
# DllImport("laserseq_c") is found through the loader's path.
set(csharp_env "LD_LIBRARY_PATH=$<TARGET_FILE_DIR:laserseq_c>")
add_test(NAME csharp.self_test
  COMMAND ${LASERSEQ_MONO} ${csharp_exe} --self-test ${PROJECT_SOURCE_DIR}/examples/sheet/cell.json
          ${PROJECT_SOURCE_DIR}/examples/sheet/contours.json)
set_tests_properties(csharp.self_test PROPERTIES FIXTURES_REQUIRED csharp_exe ENVIRONMENT "${csharp_env}"
                     TIMEOUT 300)
if(TARGET laserseq_tool)
  add_test(NAME csharp.metrics_match_tool
    COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:laserseq_tool> -DMONO=${LASERSEQ_MONO} -DEXE=${csharp_exe}
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/metrics_match_tool -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_metrics.cmake)
  set_tests_properties(csharp.metrics_match_tool PROPERTIES FIXTURES_REQUIRED csharp_exe ENVIRONMENT "${csharp_env}"
                       TIMEOUT 600)
endif()
