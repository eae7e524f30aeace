#include "pipeline/experiment_status.hpp"

#include "report/cell_name.hpp"

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <utility>

#include "config/config_loader.hpp"
#include "files/run_metadata.hpp"
#include "report/result_tables.hpp"

namespace gambench::host {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct RecordedCell {
  std::string cell_key, policy, fingerprint;
  json config;
};

// The recorded cells by name (variant, suite, training seed); unreadable files are
// left out.
std::map<std::string, RecordedCell> recorded_cells(const fs::path& folder) {
  std::map<std::string, RecordedCell> cells;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return cells;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (entry.path().extension() != ".json") continue;
    std::ifstream in(entry.path());
    const json result = json::parse(in, nullptr, false);
    if (!result.is_object() || !result.contains("data") || !result["data"].contains("cell")) continue;
    const json& cell = result["data"]["cell"];
    const json& context = result.value("context", json::object());
    if (!cell.contains("variant") || !cell.contains("training_seed") || !cell.contains("cell_key")) continue;
    cells[cell_name(cell["variant"].get<std::string>(), cell.value("suite", ""), cell["training_seed"].get<std::int64_t>())] =
        RecordedCell{cell["cell_key"].get<std::string>(), cell.value("policy", ""),
                     context.value("build_fingerprint", ""), context.value("config", json::object())};
  }
  return cells;
}

// "config (train.steps, train.warmup)": the keys whose resolved values differ.
std::string config_difference(const json& recorded, const json& planned) {
  std::string keys;
  std::size_t count = 0;
  auto note = [&](const std::string& key) {
    if (++count <= 3) keys += (keys.empty() ? "" : ", ") + key;
  };
  for (const auto& [key, value] : planned.items()) {
    if (!recorded.contains(key) || recorded[key] != value) note(key);
  }
  for (const auto& [key, value] : recorded.items()) {
    if (!planned.contains(key)) note(key);
  }
  if (count == 0) return "";
  if (count > 3) keys += ", +" + std::to_string(count - 3);
  return "config (" + keys + ")";
}

// What the whole table's recorded cells share: the demo sets and the evaluation.
struct SharedParts {
  bool scheme_differs = false, data_differs = false, evaluation_differs = false;
};

SharedParts shared_parts(const PipelinePlan& plan, const json& description) {
  json planned_demos = json::array(), recorded_demos = json::array();
  for (const auto& demos : plan.demos) planned_demos.push_back(demos.key);
  for (const auto& demos : description.value("demos", json::array())) recorded_demos.push_back(demos.value("key", ""));
  const Experiment& e = plan.experiment;
  const bool evaluation_differs = description.value("tasks", json::array()) != json(e.tasks) ||
                                  description.value("noise_seeds", json::array()) != json(e.noise_seeds) ||
                                  description.value("shifts", json::array()) != json(e.shifts);
  // Keys of another hash differ whatever they describe: the demo keys say nothing then.
  const bool scheme_differs = description.value("key_scheme", "") != kContentKeyScheme;
  return {scheme_differs, !scheme_differs && planned_demos != recorded_demos, evaluation_differs};
}

std::vector<std::string> causes_of(const CellPlan& cell, const RecordedCell& recorded, const SharedParts& shared) {
  std::vector<std::string> causes;
  if (!recorded.policy.empty() && recorded.policy != cell.policy) causes.push_back("policy");
  if (std::string config = config_difference(recorded.config, to_json(cell.config)); !config.empty()) {
    causes.push_back(std::move(config));
  }
  if (shared.scheme_differs) causes.push_back("content-key hash");
  if (shared.data_differs) causes.push_back("data");
  if (shared.evaluation_differs) causes.push_back("evaluation");
  if (!recorded.fingerprint.empty() && recorded.fingerprint != cell.fingerprint) causes.push_back("build fingerprint");
  // Every other part of the key is the same, so the plugin library's bytes differ.
  if (causes.empty()) causes.push_back("library bytes");
  return causes;
}

}  // namespace

ExperimentStatus experiment_status(const PipelinePlan& plan, const fs::path& recorded) {
  ExperimentStatus status;
  status.planned = plan.cells.size();
  const fs::path description_file = recorded / "experiment.json";
  const json description = fs::exists(description_file) ? read_json_file(description_file) : json::object();
  const SharedParts shared = shared_parts(plan, description);
  const auto cells = recorded_cells(recorded / "cells");
  for (const auto& cell : plan.cells) {
    const auto found = cells.find(cell.name());
    if (found == cells.end()) {
      status.missing.push_back(cell.name());
    } else if (found->second.cell_key == cell.cell_key) {
      ++status.current;
    } else {
      status.stale.push_back({cell.name(), causes_of(cell, found->second, shared)});
    }
  }
  return status;
}

ExperimentStatus recorded_table_status(const fs::path& recorded, const PluginRegistry& plugins) {
  const json description = read_json_file(recorded / "experiment.json");
  const fs::path source = description.value("source", "");
  fs::path file = source;
  if (source.is_relative() && !fs::exists(file)) file = recorded.parent_path().parent_path() / source;
  if (source.empty() || !fs::exists(file)) {
    throw std::runtime_error(recorded.string() + ": its experiment file '" + source.string() +
                             "' does not exist; the table cannot be checked against it");
  }
  try {
    const Experiment experiment = load_experiment(file, plugins, description.value("smoke", false), {});
    return experiment_status(plan_pipeline(experiment, plugins, ".gambench-cache", recorded.parent_path()), recorded);
  } catch (const ConfigErrors& e) {
    throw std::runtime_error(recorded.string() + ": its experiment file " + file.string() + " no longer loads: " +
                             e.what());
  }
}

std::string table_status_line(const fs::path& recorded, const PluginRegistry& plugins) {
  try {
    return recorded_table_status(recorded, plugins).summary();
  } catch (const std::exception& e) {
    return std::string("unknown: ") + e.what();
  }
}

std::string ExperimentStatus::summary() const {
  const std::string of = " of " + std::to_string(planned) + " cells";
  if (is_current()) return "current (" + std::to_string(current) + "/" + std::to_string(planned) + " cells)";
  std::string text;
  if (!stale.empty()) {
    std::map<std::string, std::size_t> by_cause;
    for (const auto& cell : stale) {
      for (const auto& cause : cell.causes) ++by_cause[cause];
    }
    std::string causes;
    for (const auto& [cause, count] : by_cause) causes += (causes.empty() ? "" : "; ") + cause + ": " + std::to_string(count);
    text = "stale: " + std::to_string(stale.size()) + of + " would be recomputed (" + causes + ")";
  }
  if (!missing.empty()) {
    text += (text.empty() ? "incomplete: " : "; incomplete: ") + std::to_string(planned - missing.size()) + of +
            " recorded";
  }
  return text;
}

}  // namespace gambench::host
