// The tables of an experiment, rebuilt from its results directory alone
// (experiment.json and cells/*.json): table.md laid out like the paper's table,
// table.csv, episodes.jsonl and report.json with the context block.
#pragma once

#include <filesystem>
#include <string>

namespace gambench::host {

struct ReportSummary {
  std::size_t cells_found = 0, cells_expected = 0;
  std::string markdown;  // table.md's text
};

// Throws std::runtime_error naming the file when experiment.json or a cell file is
// missing or malformed; cells not finished yet are listed in the table as missing.
ReportSummary write_report(const std::filesystem::path& results_dir, const std::string& command);

}  // namespace gambench::host
