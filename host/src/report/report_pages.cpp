#include "report/report_pages.hpp"

#include <boost/dll/runtime_symbol_info.hpp>
#include <cstdlib>

#include "process/subprocess.hpp"

namespace gambench::host {
namespace fs = std::filesystem;

namespace {

std::string last_line(const std::string& text) {
  std::string trimmed = text;
  while (!trimmed.empty() && (trimmed.back() == '\n' || trimmed.back() == '\r')) trimmed.pop_back();
  const auto newline = trimmed.rfind('\n');
  return newline == std::string::npos ? trimmed : trimmed.substr(newline + 1);
}

PagesOutcome run_package(const std::vector<std::string>& arguments) {
  const fs::path package = report_package_directory();
  if (!fs::exists(package / "__main__.py")) {
    return {false, "figures not drawn: gambench's report package is not at " + package.string() +
                       " (set GAMBENCH_REPORT_PACKAGE)"};
  }
  std::vector<std::string> argv{report_python(), package.string()};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  const ProcessOutput output = run_program(argv);
  if (output.exit_code == 127) {
    return {false, "figures not drawn: " + argv[0] + " could not be started (install python3 and python3-matplotlib, "
                       "or set GAMBENCH_PYTHON)"};
  }
  if (output.exit_code != 0) {
    std::string reason = last_line(output.err);
    if (reason.find("No module named 'matplotlib'") != std::string::npos) {
      reason += " (install python3-matplotlib, or set GAMBENCH_PYTHON to a python3 that has it)";
    }
    return {false, "figures not drawn: " + argv[0] + " " + package.string() + " exited with " +
                       std::to_string(output.exit_code) + ": " + reason};
  }
  return {true, last_line(output.out)};
}

}  // namespace

fs::path report_package_directory() {
  if (const char* set = std::getenv("GAMBENCH_REPORT_PACKAGE"); set != nullptr && *set != '\0') return set;
  boost::system::error_code ec;
  const fs::path exe_dir = boost::dll::program_location(ec).parent_path().string();
  const fs::path installed = exe_dir.parent_path() / "share" / "gambench" / "gambench_report";
  if (!ec && fs::exists(installed / "__main__.py")) return installed;
  return GAMBENCH_REPORT_PACKAGE_SOURCE;
}

std::string report_python() {
  if (const char* set = std::getenv("GAMBENCH_PYTHON"); set != nullptr && *set != '\0') return set;
  return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

PagesOutcome write_report_pages(const fs::path& results_dir) { return run_package({"figures", results_dir.string()}); }

PagesOutcome write_representation_analysis(const fs::path& chunk_file, const fs::path& out_dir) {
  return run_package({"representation", chunk_file.string(), "--out", out_dir.string()});
}

PagesOutcome write_results_index(const fs::path& results_root) { return run_package({"index", results_root.string()}); }

}  // namespace gambench::host
