#include "core/row_differences.hpp"

#include "core/run_metadata.hpp"

namespace gambench::host {
namespace {

std::optional<std::string> value_text(const Config& config, const std::string& key) {
  for (const auto& entry : config.entries()) {
    if (entry.name == key) return to_json(entry.value).dump();
  }
  return std::nullopt;
}

}  // namespace

std::vector<RowDifferences> differences_from_reference(const Experiment& experiment) {
  const ExperimentVariant* reference = nullptr;
  for (const auto& variant : experiment.variants) {
    if (variant.id == experiment.reference) reference = &variant;
  }
  std::vector<RowDifferences> rows;
  if (reference == nullptr) return rows;
  for (const auto& variant : experiment.variants) {
    if (&variant == reference) continue;
    RowDifferences row{variant.id, {}};
    if (variant.policy != reference->policy) {
      row.differences.push_back({"policy", "\"" + reference->policy + "\"", "\"" + variant.policy + "\""});
    }
    for (const auto& entry : variant.config.entries()) {
      const auto mine = value_text(variant.config, entry.name), theirs = value_text(reference->config, entry.name);
      if (mine != theirs) row.differences.push_back({entry.name, theirs, mine});
    }
    for (const auto& entry : reference->config.entries()) {
      if (!variant.config.contains(entry.name)) {
        row.differences.push_back({entry.name, value_text(reference->config, entry.name), std::nullopt});
      }
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace gambench::host
