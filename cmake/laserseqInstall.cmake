include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# One export set per component, so that find_package(laserseq) without components needs neither FCL nor
# libccd: laserseq (the core), collision (FCL), planning (the compiled cell pipeline, needs collision).
install(TARGETS laserseq EXPORT laserseqTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT laserseqTargets NAMESPACE laserseq:: FILE laserseqTargets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/laserseq)
foreach(_component collision planning report)
  if(TARGET laserseq_${_component})
    string(SUBSTRING ${_component} 0 1 _first)
    string(TOUPPER ${_first} _first)
    string(SUBSTRING ${_component} 1 -1 _rest)
    install(TARGETS laserseq_${_component} EXPORT laserseq${_first}${_rest}Targets
      ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
      LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
      RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    install(EXPORT laserseq${_first}${_rest}Targets NAMESPACE laserseq:: FILE laserseq${_first}${_rest}Targets.cmake
      DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/laserseq)
  endif()
endforeach()
# The C API (laserseq::c_api, liblaserseq_c.so; find_package(laserseq COMPONENTS c_api)): an export set of its
# own, and the C# bindings' source for P/Invoke users.
if(TARGET laserseq_c)
  install(TARGETS laserseq_c EXPORT laserseqCApiTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT laserseqCApiTargets NAMESPACE laserseq:: FILE laserseqCApiTargets.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/laserseq)
  install(FILES bindings/csharp/Laserseq.cs DESTINATION ${CMAKE_INSTALL_DATADIR}/laserseq/csharp)
endif()
install(DIRECTORY include/laserseq DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
configure_package_config_file(cmake/laserseqConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/laserseqConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/laserseq)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/laserseqConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/laserseqConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/laserseqConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/laserseq)
install(FILES LICENSE README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/laserseq)
