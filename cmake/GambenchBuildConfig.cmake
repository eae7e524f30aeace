# Records the build settings that decide binary compatibility between the host and
# its plugins. The compiler, C++ standard and libstdc++ ABI are read by the
# preprocessor inside each plugin's own translation unit (gambench/fingerprint.hpp);
# what only CMake knows (Bullet precision, Torch version) is written here.
find_package(Bullet QUIET)
if(BULLET_DEFINITIONS MATCHES "BT_USE_DOUBLE_PRECISION")
  set(GAMBENCH_BULLET_PRECISION "double")
else()
  set(GAMBENCH_BULLET_PRECISION "single")
endif()

find_package(Torch QUIET)
if(Torch_FOUND AND Torch_VERSION)
  set(GAMBENCH_TORCH_VERSION "${Torch_VERSION}")
elseif(Torch_FOUND)
  set(GAMBENCH_TORCH_VERSION "found")
else()
  set(GAMBENCH_TORCH_VERSION "none")
endif()

set(GAMBENCH_GENERATED_INCLUDE_DIR "${CMAKE_BINARY_DIR}/generated/include")
configure_file("${CMAKE_CURRENT_LIST_DIR}/build_config.hpp.in"
               "${GAMBENCH_GENERATED_INCLUDE_DIR}/gambench/build_config.hpp" @ONLY)
