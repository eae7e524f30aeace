// Any two rows of a recorded experiment, paired episode by episode: per task, per
// training seed and over everything, with the exact McNemar test. The tables pair each
// row only with its reference and the summary's claims pool the tasks; this answers
// "where do these two rows differ" from the recorded episodes alone.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace gambench::host {

// Episodes both rows ran (same training seed, task, shift, noise seed and grid index).
struct PairedCounts {
  std::int64_t pairs = 0, first_solved = 0, second_solved = 0, only_first = 0, only_second = 0;
  void add(bool first, bool second);
  double mcnemar_p() const;  // exact, two-sided; 1 with no discordant pair
};

struct RowComparison {
  std::string first, second;              // row ids
  std::string first_label, second_label;  // as experiment.json names them
  std::vector<std::pair<std::string, PairedCounts>> by_task;  // "task", or "task (shift)"; by name
  std::vector<std::pair<std::int64_t, PairedCounts>> by_training_seed;  // ascending
  PairedCounts all;
};

// Reads experiment_dir's experiment.json and episodes.jsonl.gz (what `gambench report`
// writes). Throws std::invalid_argument naming the folder for a row id the experiment
// does not have (listing those it has), the same id twice, or rows with no episode in
// common; std::runtime_error naming the file for a missing or malformed file.
RowComparison compare_recorded_rows(const std::filesystem::path& experiment_dir, const std::string& first,
                                    const std::string& second);

// Markdown: a title, one line on the pairing, the per-task table with its "all tasks"
// line, and the per-training-seed table.
std::string render_row_comparison(const RowComparison& comparison, const std::string& experiment_name);

}  // namespace gambench::host
