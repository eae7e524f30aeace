// Where a row's failed episodes were lost, from what every tabletop episode records: the
// furthest phase it reached (`phase_reached`: 0 approach, 1 grasped, 2 lifted 3 cm, 3 over
// the target, 4 the goal held at some step) and the task's failure reason at the end.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "report/result_tables.hpp"

namespace gambench::host {

inline constexpr std::size_t kPhases = 5;

struct RowFailures {
  std::string label;
  std::int64_t recorded = 0;  // episodes with a phase record
  std::array<std::int64_t, kPhases> failed_at{};  // failed episodes by the furthest phase reached
  std::map<std::string, std::int64_t> reasons;  // failed episodes by failure reason
  std::int64_t failed() const;
};

// Adds one episode record (episodes.jsonl) to `row`; false, and nothing added, if it has
// no phase record.
bool add_failure_episode(const nlohmann::json& episode, RowFailures& row);

// "Variant | failed | never grasped | grasped, not lifted | ...": each phase's count and
// its share of the row's failures.
TextTable failure_phase_table(const std::vector<RowFailures>& rows);

// "Variant | failed | <reason> ...": the `most` most common reasons over all rows, then
// the rest together.
TextTable failure_reason_table(const std::vector<RowFailures>& rows, std::size_t most = 5);

}  // namespace gambench::host
