# Installs the SDK (headers, generated build config, CMake package), the host and the
# assets, so a user can build a plugin out of tree with find_package(gambench) +
# gambench_add_plugin and run the installed tasks.
include(CMakePackageConfigHelpers)

install(DIRECTORY "${PROJECT_SOURCE_DIR}/host/include/gambench"
        DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
install(FILES "${GAMBENCH_GENERATED_INCLUDE_DIR}/gambench/build_config.hpp"
        DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/gambench")
install(TARGETS gambench_sdk EXPORT gambenchTargets)
install(TARGETS gambench RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
# The task plugins' URDFs, meshes and textures, found relative to the installed plugins.
install(DIRECTORY "${PROJECT_SOURCE_DIR}/assets/" DESTINATION "${GAMBENCH_ASSET_INSTALL_DIR}")

set(GAMBENCH_CMAKE_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/gambench")
install(EXPORT gambenchTargets NAMESPACE gambench:: DESTINATION "${GAMBENCH_CMAKE_INSTALL_DIR}")
configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/gambenchConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/gambenchConfig.cmake"
  INSTALL_DESTINATION "${GAMBENCH_CMAKE_INSTALL_DIR}")
write_basic_package_version_file("${PROJECT_BINARY_DIR}/gambenchConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES
  "${PROJECT_BINARY_DIR}/gambenchConfig.cmake"
  "${PROJECT_BINARY_DIR}/gambenchConfigVersion.cmake"
  "${PROJECT_SOURCE_DIR}/cmake/GambenchPlugin.cmake"
  DESTINATION "${GAMBENCH_CMAKE_INSTALL_DIR}")
