// A manifest whose struct size disagrees with the host's (a field added or removed
// without bumping the ABI version).
#include <gambench/plugin.hpp>

namespace {
const gambench::PluginManifest manifest{gambench::kAbiVersion, sizeof(gambench::PluginManifest) + 8,
                                        gambench::PluginKind::policy, "resized_policy", "manifest grew",
                                        GAMBENCH_BUILD_FINGERPRINT, nullptr, nullptr};
}
BOOST_DLL_ALIAS(manifest, gambench_manifest)
