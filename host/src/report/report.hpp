// The tables of an experiment, rebuilt from its results directory alone
// (experiment.json and cells/*.json): table.md laid out like the paper's table,
// table.csv, episodes.jsonl.gz and report.json with the context block.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace gambench::host {

struct ReportSummary {
  std::size_t cells_found = 0, cells_expected = 0;
  std::string markdown;  // table.md's text
};

// Whether a row of experiment.json trains on another demo count than the experiment's
// (a row's [data] override, as data_scaling's rows do).
bool rows_set_their_demos(const nlohmann::json& experiment);

// Throws std::runtime_error naming the file when experiment.json or a cell file is
// missing or malformed; cells not finished yet are listed in the table as missing.
ReportSummary write_report(const std::filesystem::path& results_dir, const std::string& command);

}  // namespace gambench::host
