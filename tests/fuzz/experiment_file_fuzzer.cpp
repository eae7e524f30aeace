// The experiment-file loader on arbitrary text: it may refuse (ConfigErrors, located),
// never crash. The fixture plugins give it a policy and tasks to check against.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "config/experiment.hpp"
#include "fuzz_input_file.hpp"
#include "plugin_loading/plugin_registry.hpp"

namespace {

const gambench::host::PluginRegistry& plugins() {
  static const gambench::host::PluginRegistry registry = [] {
    gambench::host::PluginRegistry loaded;
    loaded.scan({GAMBENCH_FUZZ_FIXTURE_PLUGIN_DIR});
    return loaded;
  }();
  return registry;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = gambench::fuzz::write_input(data, size, "experiment.toml");
  try {
    (void)gambench::host::load_experiment(file, plugins(), /*smoke=*/size % 2 == 1, {});
  } catch (const std::runtime_error&) {
    // Refused with a message: what a bad file should get.
  }
  return 0;
}
