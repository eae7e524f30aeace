// What each row of an experiment changes against its reference row, key by key, so a
// reader sees what a row tests: an ablation row should differ in exactly one factor.
// A factor is the policy plugin or a key both rows' policies have; keys only one of
// them has come with the policy and are listed, not counted.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "config/experiment.hpp"

namespace gambench::host {

struct ConfigDifference {
  std::string key;                       // "policy" for the plugin itself
  std::optional<std::string> reference;  // the value as TOML text; nullopt: not a key of its policy
  std::optional<std::string> row;
};

struct RowDifferences {
  std::string variant;
  std::string reference;  // the row it is compared with
  std::vector<ConfigDifference> differences;  // the policy, the demo counts, then the config in schema order
  std::size_t factors() const;
};

// One entry per row that has a reference, in the file's order.
std::vector<RowDifferences> differences_from_reference(const Experiment& experiment);

}  // namespace gambench::host
