# Install rules and the exported CMake package `ctamp`.
include(CMakePackageConfigHelpers)

set(CTAMP_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/ctamp)

install(TARGETS ${CTAMP_MODULES} ctamp_ctamp EXPORT ctampTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ${CTAMP_APPS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/ctamp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/pddl/ DESTINATION ${CTAMP_INSTALL_PDDL_DIR})
# The examples and the robot beside the domain, so that their relative paths
# (../../pddl/..., ../robots/...) hold in the prefix too.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ctamp/examples)
install(EXPORT ctampTargets NAMESPACE ctamp:: DESTINATION ${CTAMP_INSTALL_CMAKEDIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ctampConfig.cmake.in
  ${PROJECT_BINARY_DIR}/ctampConfig.cmake
  INSTALL_DESTINATION ${CTAMP_INSTALL_CMAKEDIR}
  PATH_VARS CTAMP_INSTALL_PDDL_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ctampConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ctampConfig.cmake ${PROJECT_BINARY_DIR}/ctampConfigVersion.cmake
        DESTINATION ${CTAMP_INSTALL_CMAKEDIR})
