# `cmake --install` puts the library, its headers, the dppo command and a package config into a
# prefix, so that other CMake projects can `find_package(dppo)` and link dppo::dppo.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(DPPO_INSTALL_TARGETS dppo dppo_events dppo_cli)
if(DPPO_WITH_VIZ)
  list(APPEND DPPO_INSTALL_TARGETS dppo_viz)
endif()
install(TARGETS ${DPPO_INSTALL_TARGETS} EXPORT dppoTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/dppo DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
# `dppo report`'s script, found beside the installed command
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scripts/report DESTINATION ${CMAKE_INSTALL_DATADIR}/dppo/scripts
        FILES_MATCHING PATTERN "*.py")
set(DPPO_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/dppo)
install(EXPORT dppoTargets NAMESPACE dppo:: DESTINATION ${DPPO_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/dppoConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/dppoConfig.cmake
                              INSTALL_DESTINATION ${DPPO_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dppoConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/dppoConfig.cmake ${PROJECT_BINARY_DIR}/dppoConfigVersion.cmake
        DESTINATION ${DPPO_CMAKE_DIR})
