// Figures and HTML pages of results directories. They are drawn by gambench's Python
// package (python/gambench_report, with matplotlib); the host finds it and runs it, so
// the tables never depend on Python and the figures come from the field's plotting
// library.
#pragma once

#include <filesystem>
#include <string>

namespace gambench::host {

struct PagesOutcome {
  bool written = false;
  std::string message;  // what was written, or why nothing was
};

// figures/*.png and *.svg and report.html of one results directory (its report.json
// must exist).
PagesOutcome write_report_pages(const std::filesystem::path& results_dir);

// index.html of a results root, linking every experiment's report.html.
PagesOutcome write_results_index(const std::filesystem::path& results_root);

// The representation analyses of a chunk file (gambench analyze): t-SNE, RDMs,
// Spearman rho and silhouette, with figures and analysis.json in `out_dir`.
PagesOutcome write_representation_analysis(const std::filesystem::path& chunk_file,
                                           const std::filesystem::path& out_dir);

// The package: $GAMBENCH_REPORT_PACKAGE, else share/gambench/gambench_report beside an
// installed executable, else the source tree's. The interpreter: $GAMBENCH_PYTHON,
// else /usr/bin/python3 (Debian's, with python3-matplotlib), else python3 on PATH.
std::filesystem::path report_package_directory();
std::string report_python();

}  // namespace gambench::host
