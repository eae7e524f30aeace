// One evaluated episode as result files and episode journals store it: its task and
// outcome, with the shift by name.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/rollout.hpp"

namespace gambench::host {

// "none", "visual", "camera:0.5": a shift kind and magnitude (default 1). Throws
// std::invalid_argument naming the text.
Shift parse_shift(const std::string& text);
std::string shift_name(const Shift& shift);  // inverse of parse_shift

struct EpisodeRecord {
  std::string task;
  EpisodeOutcome outcome;  // outcome.spec carries the seed and shift
};

nlohmann::json to_json(const EpisodeRecord& record);
EpisodeRecord episode_record_from_json(const nlohmann::json& json);  // inverse of to_json

}  // namespace gambench::host
