# The shared Bullet library of the task plugins: URDF loading, world, arm control,
# contacts, rendering. No task logic. Static and position independent (see core).
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)

add_library(gambench_sim STATIC
  src/arm_controller.cpp
  src/data_folder.cpp
  src/kinematics.cpp
  src/renderer.cpp
  src/widowx.cpp
  src/wrist_camera.cpp
  src/urdf_model.cpp
  src/world.cpp)
target_include_directories(gambench_sim PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
                                        PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_include_directories(gambench_sim SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(gambench_sim PUBLIC gambench::sdk Eigen3::Eigen PkgConfig::BULLET PRIVATE ${urdfdom_LIBRARIES} assimp::assimp ${CMAKE_DL_LIBS})
# Assets: GAMBENCH_ASSET_PATH first, then share/gambench/assets relative to the plugin
# folder (installed), else the source tree through the build folder's link to it. No
# path is compiled in, so a plugin's bytes (which key cells) are the same in any clone.
set(GAMBENCH_ASSET_INSTALL_DIR "${CMAKE_INSTALL_DATADIR}/gambench/assets" CACHE INTERNAL "")
file(RELATIVE_PATH installed_asset_dir "/prefix/${GAMBENCH_PLUGIN_INSTALL_DIR}" "/prefix/${GAMBENCH_ASSET_INSTALL_DIR}")
target_compile_definitions(gambench_sim PRIVATE "GAMBENCH_INSTALLED_ASSET_DIR=\"${installed_asset_dir}\"")
file(CREATE_LINK "${PROJECT_SOURCE_DIR}" "${CMAKE_BINARY_DIR}/gambench-source" SYMBOLIC)
gambench_set_warnings(gambench_sim)

