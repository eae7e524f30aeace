// How a row is evaluated beyond its policy's config: [[variant]] evaluation =
// { temporal_ensemble = 0.01 }. A row that differs from another in these settings alone
// shares its checkpoints, so a closed-loop lever costs the evaluation only.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "config/config_loader.hpp"

namespace gambench::host {

struct RowEvaluation {
  // ACT's temporal ensembling, weight exp(-m i) with i = 0 the oldest prediction: the
  // policy is asked at every step and the overlapping chunks are averaged.
  std::optional<double> temporal_ensemble;
  bool any() const { return temporal_ensemble.has_value(); }
};

// Reads a variant's evaluation = { ... }; problems go to diagnostics, located.
RowEvaluation read_row_evaluation(const toml::node& node, const std::string& subject,
                                  std::vector<ConfigDiagnostic>& diagnostics);

}  // namespace gambench::host
