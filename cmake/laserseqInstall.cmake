include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(_laserseq_targets laserseq)
if(TARGET laserseq_collision)
  list(APPEND _laserseq_targets laserseq_collision)
endif()
install(TARGETS ${_laserseq_targets} EXPORT laserseqTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/laserseq DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT laserseqTargets NAMESPACE laserseq:: FILE laserseqTargets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/laserseq)
configure_package_config_file(cmake/laserseqConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/laserseqConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/laserseq)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/laserseqConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/laserseqConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/laserseqConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/laserseq)
install(FILES LICENSE README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/laserseq)
