// How a cell is named in logs, tables and `gambench cell`: variant, suite (in an
// experiment with [[suite]] tables) and training seed.
#pragma once

#include <cstdint>
#include <string>

namespace gambench::host {

// "gam/seed0", or "gam/spatial/seed0" in an experiment with suites.
inline std::string cell_name(const std::string& variant, const std::string& suite, std::int64_t training_seed) {
  return variant + (suite.empty() ? "" : "/" + suite) + "/seed" + std::to_string(training_seed);
}

}  // namespace gambench::host
