#include "process/saf_tool_runner.hpp"

#include <boost/dll/runtime_symbol_info.hpp>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "process/subprocess.hpp"

namespace gambench::host {
namespace fs = std::filesystem;

fs::path saf_tool_path() {
  boost::dll::fs::error_code ec;
  const fs::path tool = fs::path(boost::dll::program_location(ec).parent_path().string()) / "gambench-saf";
  if (ec || !fs::exists(tool)) {
    throw std::runtime_error("gambench-saf not found beside the gambench executable (" + tool.string() +
                             "); it is built with the policy plugins");
  }
  return tool;
}

std::vector<Waypoint7> canonical_shapes(const std::vector<Waypoint7>& waypoints, std::size_t chunk_length,
                                        const std::string& axes, const fs::path& scratch_dir) {
  if (waypoints.empty()) return {};
  const std::string stem = "gambench_saf_" + std::to_string(::getpid());
  const fs::path in = scratch_dir / (stem + "_in.csv"), out = scratch_dir / (stem + "_out.csv");
  {
    std::ofstream file(in);
    file.precision(17);
    for (const auto& w : waypoints) {
      for (std::size_t i = 0; i < w.size(); ++i) file << (i ? "," : "") << w[i];
      file << "\n";
    }
    if (!file) throw std::runtime_error(in.string() + ": cannot be written");
  }
  const ProcessOutput result = run_program({saf_tool_path().string(), "--chunk-length", std::to_string(chunk_length),
                                            "--axes", axes, "--in", in.string(), "--out", out.string()});
  fs::remove(in);
  if (result.exit_code != 0) {
    fs::remove(out);
    throw std::runtime_error("gambench-saf failed (exit " + std::to_string(result.exit_code) + "): " + result.err);
  }
  std::vector<Waypoint7> canonical;
  std::ifstream file(out);
  for (std::string line; std::getline(file, line);) {
    if (line.empty() || line[0] == '#' || line[0] == 'x') continue;  // comments, a header row
    std::istringstream row(line);
    Waypoint7& w = canonical.emplace_back();
    for (std::size_t i = 0; i < w.size(); ++i) {
      std::string cell;
      std::getline(row, cell, ',');
      w[i] = std::stod(cell);
    }
  }
  fs::remove(out);
  if (canonical.size() != waypoints.size()) {
    throw std::runtime_error("gambench-saf returned " + std::to_string(canonical.size()) + " canonical waypoints for " +
                             std::to_string(waypoints.size()));
  }
  return canonical;
}

}  // namespace gambench::host
