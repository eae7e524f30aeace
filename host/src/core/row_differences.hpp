// What each row of an experiment changes against its reference row, key by key, so a
// reader sees what a row tests: an ablation row should differ in exactly one factor.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/experiment.hpp"

namespace gambench::host {

struct ConfigDifference {
  std::string key;                       // "policy" for the plugin itself
  std::optional<std::string> reference;  // the value as TOML text; nullopt: not a key of its policy
  std::optional<std::string> row;
};

struct RowDifferences {
  std::string variant;
  std::vector<ConfigDifference> differences;  // the policy first, then in the row's schema order
};

// One entry per row but the reference, in the file's order.
std::vector<RowDifferences> differences_from_reference(const Experiment& experiment);

}  // namespace gambench::host
