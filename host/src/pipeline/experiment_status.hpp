// Whether a recorded table is still what this build and its experiment file would
// compute: each planned cell's key against the key of the recorded cell of the same
// variant and training seed. A key differs when any part of what it hashes does, so a
// stale cell is explained by comparing the parts the recorded files keep (config, demo
// keys, evaluation, build fingerprint, policy); what is left is the library's bytes.
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "pipeline/pipeline.hpp"

namespace gambench::host {

struct StaleCell {
  std::string name;                  // "gam/seed0"
  std::vector<std::string> causes;   // "config (train.steps)", "data", "library bytes", ...
};

struct ExperimentStatus {
  std::size_t planned = 0;  // cells the experiment file plans now
  std::size_t current = 0;  // recorded with the key this build computes
  std::vector<StaleCell> stale;
  std::vector<std::string> missing;  // planned cells with no recorded result

  bool is_current() const { return stale.empty() && missing.empty(); }
  // One line: "current (21/21 cells)", "stale: 21 of 21 cells would be recomputed
  // (library bytes: 21)", "incomplete: 3 of 6 cells recorded", or both of the last two.
  std::string summary() const;
};

// The status of the table recorded in `recorded` (a results/<experiment>/ folder with
// experiment.json and cells/) against `plan`. A cell file that cannot be read counts
// as missing.
ExperimentStatus experiment_status(const PipelinePlan& plan, const std::filesystem::path& recorded);

// The same for a recorded folder alone: plans the experiment file its experiment.json
// names (its `source`, relative to the working directory or to the folder's results
// root's parent) at the scale it was recorded at (smoke or not), with `plugins`.
// Throws std::runtime_error naming the folder when the file is gone or no longer loads.
ExperimentStatus recorded_table_status(const std::filesystem::path& recorded, const PluginRegistry& plugins);

// recorded_table_status() as one line, or "unknown: WHY" when it cannot be worked out.
std::string table_status_line(const std::filesystem::path& recorded, const PluginRegistry& plugins);

}  // namespace gambench::host
