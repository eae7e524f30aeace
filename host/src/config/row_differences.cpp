#include "config/row_differences.hpp"

#include "files/run_metadata.hpp"

namespace gambench::host {
namespace {

std::optional<std::string> value_text(const Config& config, const std::string& key) {
  for (const auto& entry : config.entries()) {
    if (entry.name == key) return to_json(entry.value).dump();
  }
  return std::nullopt;
}

// A row's own demo counts are a factor like a config key.
void add_demo_count_differences(const Experiment& experiment, const ExperimentVariant& variant,
                                const ExperimentVariant& reference, RowDifferences& row) {
  const DemoCounts mine = row_demo_counts(experiment, variant), theirs = row_demo_counts(experiment, reference);
  if (mine.training != theirs.training) {
    row.differences.push_back({"data.demos_per_task", std::to_string(theirs.training), std::to_string(mine.training)});
  }
  if (mine.held_out != theirs.held_out) {
    row.differences.push_back(
        {"data.held_out_demos_per_task", std::to_string(theirs.held_out), std::to_string(mine.held_out)});
  }
}

std::string ensemble_text(const RowEvaluation& evaluation) {
  return evaluation.temporal_ensemble ? to_json(ConfigValue{*evaluation.temporal_ensemble}).dump() : "off";
}

void add_evaluation_differences(const ExperimentVariant& variant, const ExperimentVariant& reference,
                                RowDifferences& row) {
  const auto mine = ensemble_text(variant.evaluation), theirs = ensemble_text(reference.evaluation);
  if (mine != theirs) row.differences.push_back({"evaluation.temporal_ensemble", theirs, mine});
}

}  // namespace

std::size_t RowDifferences::factors() const {
  std::size_t count = 0;
  for (const auto& d : differences) count += d.reference.has_value() && d.row.has_value();
  return count;
}

std::vector<RowDifferences> differences_from_reference(const Experiment& experiment) {
  const auto find = [&](const std::string& id) -> const ExperimentVariant* {
    for (const auto& variant : experiment.variants) {
      if (variant.id == id) return &variant;
    }
    return nullptr;
  };
  std::vector<RowDifferences> rows;
  for (const auto& variant : experiment.variants) {
    const ExperimentVariant* reference = find(variant.reference);
    if (reference == nullptr) continue;
    RowDifferences row{variant.id, reference->id, {}};
    if (variant.policy != reference->policy) {
      row.differences.push_back({"policy", "\"" + reference->policy + "\"", "\"" + variant.policy + "\""});
    }
    add_demo_count_differences(experiment, variant, *reference, row);
    add_evaluation_differences(variant, *reference, row);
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
