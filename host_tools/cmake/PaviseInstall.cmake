if(NOT PAVISE_INSTALL)
  return()
endif()
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS pavise_runtime EXPORT paviseTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/pavise DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY gen/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pavise/gen FILES_MATCHING PATTERN "*.hpp")
install(EXPORT paviseTargets NAMESPACE pavise:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pavise)

configure_package_config_file(host_tools/cmake/paviseConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/paviseConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pavise)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/paviseConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/paviseConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/paviseConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pavise)
