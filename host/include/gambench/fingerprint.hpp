// The build fingerprint: the settings under which C++ objects can safely cross
// between the host and a plugin. Evaluated by the preprocessor in the translation
// unit that registers a plugin (or in the host), so it describes that binary's build.
#pragma once

#include <cstddef>  // defines _GLIBCXX_USE_CXX11_ABI

#include "gambench/build_config.hpp"

#define GAMBENCH_DETAIL_STRINGIFY_IMPL(x) #x
#define GAMBENCH_DETAIL_STRINGIFY(x) GAMBENCH_DETAIL_STRINGIFY_IMPL(x)

#if defined(__clang__)
#define GAMBENCH_DETAIL_COMPILER                                          \
  "clang-" GAMBENCH_DETAIL_STRINGIFY(__clang_major__) "." GAMBENCH_DETAIL_STRINGIFY( \
      __clang_minor__) "." GAMBENCH_DETAIL_STRINGIFY(__clang_patchlevel__)
#elif defined(__GNUC__)
#define GAMBENCH_DETAIL_COMPILER                                      \
  "gcc-" GAMBENCH_DETAIL_STRINGIFY(__GNUC__) "." GAMBENCH_DETAIL_STRINGIFY( \
      __GNUC_MINOR__) "." GAMBENCH_DETAIL_STRINGIFY(__GNUC_PATCHLEVEL__)
#else
#define GAMBENCH_DETAIL_COMPILER "unknown"
#endif

#if defined(_GLIBCXX_USE_CXX11_ABI)
#define GAMBENCH_DETAIL_CXX11_ABI GAMBENCH_DETAIL_STRINGIFY(_GLIBCXX_USE_CXX11_ABI)
#else
#define GAMBENCH_DETAIL_CXX11_ABI "n/a"
#endif

// gambench_add_plugin() passes the plugin's own build type; the SDK's is the fallback.
#if defined(GAMBENCH_PLUGIN_BUILD_TYPE)
#define GAMBENCH_DETAIL_BUILD_TYPE GAMBENCH_PLUGIN_BUILD_TYPE
#else
#define GAMBENCH_DETAIL_BUILD_TYPE GAMBENCH_SDK_BUILD_TYPE
#endif

// "key=value;key=value": the loader compares it field by field.
#define GAMBENCH_BUILD_FINGERPRINT                                          \
  "compiler=" GAMBENCH_DETAIL_COMPILER                                      \
  ";cxx=" GAMBENCH_DETAIL_STRINGIFY(__cplusplus)                            \
  ";cxx11_abi=" GAMBENCH_DETAIL_CXX11_ABI                                   \
  ";bullet=" GAMBENCH_SDK_BULLET_PRECISION                                  \
  ";torch=" GAMBENCH_SDK_TORCH_VERSION                                      \
  ";build=" GAMBENCH_DETAIL_BUILD_TYPE
