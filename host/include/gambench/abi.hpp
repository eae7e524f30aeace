// The ABI contract between the host and its plugins.
#pragma once

#include <cstdint>

// Everything a plugin and the host share lives in gambench::abi_v4; an incompatible
// change bumps both the inline namespace and kAbiVersion so old plugins are refused
// by the loader instead of crashing.
#define GAMBENCH_ABI_NAMESPACE abi_v4

// SDK types are thrown and caught across the plugin boundary; plugins are built with
// hidden visibility, so those types must keep default visibility for RTTI to match.
#define GAMBENCH_SDK_API __attribute__((visibility("default")))

namespace gambench::inline GAMBENCH_ABI_NAMESPACE {

inline constexpr std::uint32_t kAbiVersion = 4;

}  // namespace gambench::inline GAMBENCH_ABI_NAMESPACE
