// One evaluated episode as result files and episode journals store it: its task and
// outcome, with the shift by name.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/shift_name.hpp"
#include "evaluation/rollout.hpp"

namespace gambench::host {

struct EpisodeRecord {
  std::string task;
  EpisodeOutcome outcome;  // outcome.spec carries the seed and shift
};

nlohmann::json to_json(const EpisodeRecord& record);
// A task's diagnostics as one JSON object, name to value (records and traces).
nlohmann::json diagnostics_json(const std::vector<NamedValue>& diagnostics);
EpisodeRecord episode_record_from_json(const nlohmann::json& json);  // inverse of to_json

}  // namespace gambench::host
