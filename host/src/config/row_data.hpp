// A row's own demonstration counts: [[variant]] data = { demos_per_task = 200 }. Every
// row of an experiment shares one demo set per task, collected at the largest count any
// row asks for, with the held-out demos after all the training ones. A row trains on the
// first demos_per_task training demos of each set and is measured on the first
// held_out_demos_per_task held-out ones, so the first 50 demos of a 200-demo set are the
// 50-demo set, and every row is measured on the same held-out demos.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "config/config_loader.hpp"

namespace gambench::host {

struct Experiment;
struct ExperimentVariant;

struct DataOverride {
  std::optional<std::int64_t> demos_per_task, held_out_demos_per_task;
  bool any() const { return demos_per_task.has_value() || held_out_demos_per_task.has_value(); }
};

struct DemoCounts {
  std::int64_t training = 0, held_out = 0;
  bool operator==(const DemoCounts&) const = default;
};

// The counts a row trains and is measured on. A row's own counts shrink with the
// experiment at --smoke or --demos: in proportion to demos_per_task against the count
// the file's [data] gives.
DemoCounts row_demo_counts(const Experiment& experiment, const ExperimentVariant& variant);

// What each task's shared demo set holds: the largest counts of any row.
DemoCounts shared_demo_counts(const Experiment& experiment);

// Reads a variant's data = { ... }; problems go to diagnostics, located.
DataOverride read_data_override(const toml::node& node, const std::string& subject,
                                std::vector<ConfigDiagnostic>& diagnostics);

}  // namespace gambench::host
