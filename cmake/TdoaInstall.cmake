# Installs the library as a relocatable CMake package: find_package(tdoa) -> tdoa::tdoa.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(TDOA_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/tdoa)

install(TARGETS tdoa EXPORT tdoaTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/tdoa DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT tdoaTargets NAMESPACE tdoa:: DESTINATION ${TDOA_CMAKE_DIR})

configure_package_config_file(cmake/tdoaConfig.cmake.in
  ${PROJECT_BINARY_DIR}/tdoaConfig.cmake
  INSTALL_DESTINATION ${TDOA_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/tdoaConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/tdoaConfig.cmake ${PROJECT_BINARY_DIR}/tdoaConfigVersion.cmake
  DESTINATION ${TDOA_CMAKE_DIR})

if(TDOA_BUILD_APPS)
  install(TARGETS tdoa_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
