// The summary of every recorded experiment under a results folder: for each, its
// question, its size and commit, each row's success with the seed bootstrap interval,
// and each claim of the paper it tests, with the paired p-value and whether the
// recorded cells agree. Written from the results alone (experiment.json,
// episodes.jsonl.gz, report.json of each experiment), never by hand.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace gambench::host {

struct ResultsSummary {
  std::string markdown;
  int experiments = 0;
};

// The verdict on a claim "better solves more than worse" from a paired comparison.
// agrees / contradicts need p < 0.05; anything else is not resolved at that size.
enum class ClaimVerdict { agrees, contradicts, unresolved };
ClaimVerdict claim_verdict(double better_rate, double worse_rate, double p);
const char* to_string(ClaimVerdict verdict);

// Whether a recorded folder's table is what this build would compute (one line, e.g.
// ExperimentStatus::summary()); the summary prints it beside each experiment.
using TableStatus = std::function<std::string(const std::filesystem::path& recorded_folder)>;

// Reads every immediate sub-folder of `results_root` that holds experiment.json and
// an episodes file (episodes.jsonl.gz, or an older folder's episodes.jsonl; sorted by name) and writes results_root/README.md. Throws
// std::runtime_error naming the folder when it holds no experiment, and naming the
// file of any experiment that cannot be read.
ResultsSummary write_results_summary(const std::filesystem::path& results_root, const std::string& command,
                                     const TableStatus& status_of);

}  // namespace gambench::host
