// Behaviour modes of a table's rows, from the episodes of tasks that label them (their
// diagnostics `mode`, `mode_switches`, `modes`): the normalised entropy of the modes of
// the successful episodes, with a bootstrap interval over training seeds and grid
// configurations, and the share of episodes that switch mode midway.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "report/result_tables.hpp"
#include "report/statistics.hpp"

namespace gambench::host {

// The modes of one row's episodes, one column at a time.
struct RowModes {
  std::string label;
  // Per column: each episode with a mode record, labelled by its mode if it succeeded,
  // else -1 (stratum: its task, so a column of several tasks weighs them equally).
  std::vector<std::vector<LabelledOutcome>> outcomes;
  std::vector<std::int64_t> switched, recorded;  // per column: episodes that switched, with a record
  int modes = 0;  // how many modes the tasks have (the largest)
};

// Adds one episode record (episodes.jsonl) of `column` to `row`; false, and nothing
// added, if it has no mode diagnostics.
bool add_mode_episode(const nlohmann::json& episode, std::size_t column, std::int64_t stratum,
                      std::int64_t training_seed, RowModes& row);

// The row's entropy over `columns` (each task weighted equally), and its interval;
// the value is empty where no episode of them succeeded.
struct ModeEntropy {
  std::optional<double> value;
  std::optional<Interval> interval;
  std::int64_t successes = 0;
};
ModeEntropy mode_entropy(const RowModes& row, const std::vector<std::size_t>& columns);
// Over every column the row has episodes in.
ModeEntropy mode_entropy(const RowModes& row);

// "Variant | <column> ... | Average": entropy [interval] (successful episodes), and a
// second table of the share of episodes that switched mode.
TextTable mode_entropy_table(const std::vector<RowModes>& rows, const std::vector<std::string>& headers);
TextTable mode_switch_table(const std::vector<RowModes>& rows, const std::vector<std::string>& headers);

}  // namespace gambench::host
