cmake_minimum_required(VERSION 3.25)
project(gambench VERSION 0.1.0 DESCRIPTION "Plugin-based Bullet benchmark for robot action representations" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(GAMBENCH_BUILD_TESTS "Build the test suite" ON)
option(GAMBENCH_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(GAMBENCH_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(GAMBENCH_BUILD_POLICIES "Build the policy plugins (libtorch)" ON)
option(GAMBENCH_BUILD_FUZZERS "Build the libFuzzer targets (clang; the sanitize preset)" OFF)
set(GAMBENCH_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list (empty: none)")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# No checkout path in any binary (__FILE__ in assertions and torch checks, debug
# info): a plugin's bytes key its cells, and two clones must build the same bytes.
add_compile_options("-ffile-prefix-map=${PROJECT_SOURCE_DIR}/=" "-ffile-prefix-map=${CMAKE_BINARY_DIR}/=")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(GambenchWarnings)

if(GAMBENCH_SANITIZE)
  add_compile_options(-fsanitize=${GAMBENCH_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${GAMBENCH_SANITIZE})
endif()
if(GAMBENCH_BUILD_FUZZERS)
  # Coverage for libFuzzer in every library; only the fuzzers link its main().
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Every in-tree plugin lands here; the host searches <exe dir>/plugins first.
set(GAMBENCH_PLUGIN_OUTPUT_DIR "${CMAKE_BINARY_DIR}/plugins")
set(GAMBENCH_PLUGIN_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/gambench/plugins")

include(GambenchBuildConfig)   # generates gambench/build_config.hpp (fingerprint inputs)
include(GambenchPlugin)        # gambench_add_plugin()

add_subdirectory(host)
add_subdirectory(plugins)

if(GAMBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GAMBENCH_BUILD_FUZZERS)
  if(NOT GAMBENCH_BUILD_TESTS)
    add_subdirectory(tests/plugins)   # the experiment-file fuzzer loads the fixture plugins
  endif()
  add_subdirectory(tests/fuzz)
endif()
if(GAMBENCH_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(GambenchInstall)
