# laserseq::c_api: the C API (include/laserseq/c_api.h) as a shared library, liblaserseq_c.so, for C and for
# any language with a C FFI (bindings/csharp). It links the static laserseq libraries in and exports only the
# ls_* functions: no C++ symbol of laserseq or its dependencies is visible to its users.
add_library(laserseq_c SHARED c_api.cpp)
add_library(laserseq::c_api ALIAS laserseq_c)
target_link_libraries(laserseq_c PRIVATE laserseq::planning)
target_include_directories(laserseq_c PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(laserseq_c PRIVATE
  LASERSEQ_C_API_BUILD
  LASERSEQ_PROJECT_VERSION="${PROJECT_VERSION}"
  LASERSEQ_PROJECT_VERSION_MAJOR=${PROJECT_VERSION_MAJOR}
  LASERSEQ_PROJECT_VERSION_MINOR=${PROJECT_VERSION_MINOR}
  LASERSEQ_PROJECT_VERSION_PATCH=${PROJECT_VERSION_PATCH})
set_target_properties(laserseq_c PROPERTIES
  EXPORT_NAME c_api
  OUTPUT_NAME laserseq_c
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT APPLE)
  # Only ls_* is exported (the static libraries' and the standard library's template instances stay
  # inside); an unresolved symbol is a link error here, not at load time.
  target_link_options(laserseq_c PRIVATE LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map
                      LINKER:--no-undefined)
  set_property(TARGET laserseq_c APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
endif()
laserseq_set_warnings(laserseq_c)
