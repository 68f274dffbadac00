# Install and export rules: `find_package(pavise)` gives pavise::runtime (the release runtime), pavise::tables (the
# committed tables and their registry) and pavise::headers (what both include) from an installed copy.
# Everything here is in the install component "pavise_runtime" (cmake --install <build> --component pavise_runtime);
# tests/consumer/run_consumer_test.cmake checks the result.
if(NOT PAVISE_INSTALL)
  return()
endif()
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(PAVISE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/pavise)

install(TARGETS pavise_headers pavise_runtime pavise_tables EXPORT paviseTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT pavise_runtime
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/pavise DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        COMPONENT pavise_runtime FILES_MATCHING PATTERN "*.hpp")
# The generated headers, included as <pavise/gen/NAME.hpp> (the build tree copies them to the same shape).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/gen/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pavise/gen
        COMPONENT pavise_runtime FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
install(EXPORT paviseTargets NAMESPACE pavise:: DESTINATION ${PAVISE_INSTALL_CMAKEDIR} COMPONENT pavise_runtime)

configure_package_config_file(${PROJECT_SOURCE_DIR}/host_tools/cmake/paviseConfig.cmake.in
  ${PROJECT_BINARY_DIR}/paviseConfig.cmake
  INSTALL_DESTINATION ${PAVISE_INSTALL_CMAKEDIR})
# 0.x: a minor version may break the API, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/paviseConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/paviseConfig.cmake ${PROJECT_BINARY_DIR}/paviseConfigVersion.cmake
        DESTINATION ${PAVISE_INSTALL_CMAKEDIR} COMPONENT pavise_runtime)
