// The plugin manifest and the macros that register a plugin.
//
//   #include <gambench/plugin.hpp>
//   class MyPolicy final : public gambench::Policy { ... };
//   GAMBENCH_REGISTER_POLICY(MyPolicy, "my_policy", "one line saying what it is")
//
// A task family (GAMBENCH_REGISTER_TASK_FAMILY) is one library whose tasks are files:
// the host registers a task for every file it reads (see task_family.hpp).
//
// A plugin exports exactly one symbol, the alias "gambench_manifest", pointing at a
// PluginManifest. The host reads abi_version and struct_size first and trusts the rest
// only if both match; then it compares build fingerprints before calling create.
#pragma once

#include <boost/dll/alias.hpp>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>

#include "gambench/abi.hpp"
#include "gambench/fingerprint.hpp"
#include "gambench/policy.hpp"
#include "gambench/task.hpp"
#include "gambench/task_family.hpp"

namespace gambench::inline GAMBENCH_ABI_NAMESPACE {

enum class PluginKind : std::uint32_t { policy = 1, task = 2, task_family = 3 };

inline const char* to_string(PluginKind kind) {
  switch (kind) {
    case PluginKind::policy: return "policy";
    case PluginKind::task: return "task";
    case PluginKind::task_family: return "task family";
  }
  return "unknown";
}

inline constexpr const char* kManifestSymbol = "gambench_manifest";

struct PluginManifest {
  // These two fields stay first in every ABI version.
  std::uint32_t abi_version;
  std::uint32_t struct_size;
  PluginKind kind;
  const char* name;
  const char* description;
  const char* build_fingerprint;
  // Returns a Policy*, Task* or TaskFamily* (by kind) as void*, or nullptr after writing a
  // NUL-terminated reason of at most capacity bytes into error. Never throws.
  void* (*create)(char* error, std::size_t capacity) noexcept;
  void (*destroy)(void* object) noexcept;
};

namespace detail {

inline void copy_message(const char* message, char* error, std::size_t capacity) noexcept {
  if (error == nullptr || capacity == 0) return;
  std::strncpy(error, message, capacity - 1);
  error[capacity - 1] = '\0';
}

template <typename Interface, typename Implementation>
void* create_guarded(char* error, std::size_t capacity) noexcept {
  try {
    Interface* object = new Implementation();
    return static_cast<void*>(object);
  } catch (const std::exception& e) {
    copy_message(e.what(), error, capacity);
  } catch (...) {
    copy_message("unknown exception (not derived from std::exception)", error, capacity);
  }
  return nullptr;
}

template <typename Interface>
void destroy_object(void* object) noexcept {
  delete static_cast<Interface*>(object);
}

}  // namespace detail
}  // namespace gambench::inline GAMBENCH_ABI_NAMESPACE

#define GAMBENCH_DETAIL_REGISTER(kind_value, Interface, Implementation, plugin_name, plugin_description) \
  namespace {                                                                                         \
  void* gambench_detail_create(char* error, std::size_t capacity) noexcept {                          \
    return ::gambench::detail::create_guarded<Interface, Implementation>(error, capacity);            \
  }                                                                                                   \
  void gambench_detail_destroy(void* object) noexcept {                                               \
    ::gambench::detail::destroy_object<Interface>(object);                                            \
  }                                                                                                   \
  const ::gambench::PluginManifest gambench_detail_manifest{                                          \
      ::gambench::kAbiVersion,                                                                        \
      static_cast<std::uint32_t>(sizeof(::gambench::PluginManifest)),                                 \
      kind_value,                                                                                     \
      plugin_name,                                                                                    \
      plugin_description,                                                                             \
      GAMBENCH_BUILD_FINGERPRINT,                                                                     \
      &gambench_detail_create,                                                                        \
      &gambench_detail_destroy};                                                                      \
  }                                                                                                   \
  BOOST_DLL_ALIAS(gambench_detail_manifest, gambench_manifest)

#define GAMBENCH_REGISTER_POLICY(Implementation, plugin_name, plugin_description)             \
  GAMBENCH_DETAIL_REGISTER(::gambench::PluginKind::policy, ::gambench::Policy, Implementation, \
                           plugin_name, plugin_description)

#define GAMBENCH_REGISTER_TASK(Implementation, plugin_name, plugin_description)           \
  GAMBENCH_DETAIL_REGISTER(::gambench::PluginKind::task, ::gambench::Task, Implementation, \
                           plugin_name, plugin_description)

#define GAMBENCH_REGISTER_TASK_FAMILY(Implementation, plugin_name, plugin_description)                   \
  GAMBENCH_DETAIL_REGISTER(::gambench::PluginKind::task_family, ::gambench::TaskFamily, Implementation, \
                           plugin_name, plugin_description)
