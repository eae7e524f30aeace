// A manifest from a future SDK: the loader must stop after reading abi_version.
#include <gambench/plugin.hpp>

namespace {
const gambench::PluginManifest manifest{1000, sizeof(gambench::PluginManifest), gambench::PluginKind::policy,
                                        "future_policy", "built for ABI 1000",
                                        GAMBENCH_BUILD_FINGERPRINT, nullptr, nullptr};
}
BOOST_DLL_ALIAS(manifest, gambench_manifest)
