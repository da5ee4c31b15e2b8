# install() rules and the CMake package, so `find_package(vkvol)` + `vkvol::engine` work.
include(CMakePackageConfigHelpers)

install(TARGETS vkvol_engine EXPORT vkvolTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/engine/include/vkvol DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
if(TARGET vkvol_distributed)
  install(TARGETS vkvol_distributed EXPORT vkvolTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(FILES ${PROJECT_SOURCE_DIR}/engine/distributed/include/vkvol/distributed.h
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vkvol)
endif()
install(FILES ${VKVOL_GENERATED_INCLUDE}/vkvol/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vkvol)
install(EXPORT vkvolTargets NAMESPACE vkvol:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vkvol)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/vkvolConfig.cmake.in
  ${PROJECT_BINARY_DIR}/vkvolConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vkvol)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/vkvolConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/vkvolConfig.cmake ${PROJECT_BINARY_DIR}/vkvolConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vkvol)
