#include "config/row_data.hpp"

#include <algorithm>
#include <cmath>

#include "config/experiment.hpp"

namespace gambench::host {
namespace {

ConfigSchema data_override_schema() {
  ConfigSchema schema;
  schema.integer("demos_per_task", 50, 1.0, {}, "this row trains on the first this many demos of each task");
  schema.integer("held_out_demos_per_task", 5, 0.0, {}, "this row is measured on the first this many held-out demos");
  return schema;
}

std::int64_t scaled(std::int64_t count, const Experiment& e, std::int64_t at_least) {
  if (e.written_demos_per_task <= 0 || e.demos_per_task == e.written_demos_per_task) return count;
  const double ratio = static_cast<double>(e.demos_per_task) / static_cast<double>(e.written_demos_per_task);
  return std::max<std::int64_t>(at_least, std::llround(static_cast<double>(count) * ratio));
}

}  // namespace

DemoCounts row_demo_counts(const Experiment& experiment, const ExperimentVariant& variant) {
  DemoCounts counts{experiment.demos_per_task, experiment.held_out_demos_per_task};
  if (variant.data.demos_per_task) counts.training = scaled(*variant.data.demos_per_task, experiment, 1);
  if (variant.data.held_out_demos_per_task) counts.held_out = scaled(*variant.data.held_out_demos_per_task, experiment, 0);
  return counts;
}

DemoCounts shared_demo_counts(const Experiment& experiment) {
  DemoCounts shared{experiment.demos_per_task, experiment.held_out_demos_per_task};
  for (const auto& variant : experiment.variants) {
    const DemoCounts row = row_demo_counts(experiment, variant);
    shared.training = std::max(shared.training, row.training);
    shared.held_out = std::max(shared.held_out, row.held_out);
  }
  return shared;
}

DataOverride read_data_override(const toml::node& node, const std::string& subject,
                                std::vector<ConfigDiagnostic>& diagnostics) {
  DataOverride data;
  const toml::table* table = node.as_table();
  if (table == nullptr) {
    diagnostics.push_back({location_of(node), subject + ": 'data' must be a table, e.g. data = { demos_per_task = 100 }"});
    return data;
  }
  if (table->empty()) {
    diagnostics.push_back({location_of(node), subject + ": 'data' sets nothing; give demos_per_task or "
                                                        "held_out_demos_per_task, or leave it out"});
    return data;
  }
  const Config values = validate_table(*table, data_override_schema(), location_of(node), subject + " data", diagnostics);
  if (table->contains("demos_per_task") && values.contains("demos_per_task")) {
    data.demos_per_task = values.integer("demos_per_task");
  }
  if (table->contains("held_out_demos_per_task") && values.contains("held_out_demos_per_task")) {
    data.held_out_demos_per_task = values.integer("held_out_demos_per_task");
  }
  return data;
}

}  // namespace gambench::host
