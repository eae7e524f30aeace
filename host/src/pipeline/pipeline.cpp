#include "pipeline/pipeline.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <algorithm>
#include <map>

#include <gambench/atomic_write.hpp>
#include <gambench/content_hash.hpp>
#include "evaluation/evaluation.hpp"
#include "evaluation/journalled_evaluation.hpp"
#include "evaluation/training_run.hpp"
#include "files/file_lock.hpp"
#include "files/run_metadata.hpp"
#include "report/result_tables.hpp"

namespace gambench::host {

std::string content_key(const nlohmann::json& description) { return Fnv1a().update(description.dump()).hex(); }

std::filesystem::path snapshot_experiment_file(const std::filesystem::path& file, const std::filesystem::path& cache) {
  const std::string text = read_file_bytes(file);
  const std::filesystem::path copy = std::filesystem::absolute(cache / "experiments" /
                                                               (file.stem().string() + "-" + content_key(text) + ".toml"));
  if (!std::filesystem::exists(copy)) write_file_atomically(copy, text);
  return copy;
}

PipelinePlan plan_pipeline(const Experiment& experiment, const PluginRegistry& plugins,
                           const std::filesystem::path& cache, const std::filesystem::path& results_root) {
  // Library bytes (and a task file's) are hashed once per plugin: variants often share
  // one policy plugin, and every cell child plans the whole experiment again.
  std::map<std::vector<std::filesystem::path>, std::string> library_keys;
  auto library_key = [&](const PluginRecord& record) -> const std::string& {
    auto found = library_keys.find(record.key_files);
    if (found == library_keys.end()) found = library_keys.emplace(record.key_files, file_content_key(record.key_files)).first;
    return found->second;
  };
  PipelinePlan plan;
  plan.experiment = experiment;
  plan.cache = cache;
  plan.results = results_root / (experiment.name + (experiment.smoke ? "-smoke" : ""));
  std::map<std::string, std::string> data_key_of;  // task -> its demo set's key
  const DemoCounts shared = shared_demo_counts(experiment);
  for (const auto& task : experiment.tasks) {
    const PluginRecord* record = plugins.find(PluginKind::task, task);
    DemoSet demos;
    demos.task = task;
    demos.description = {{"task", task},
                         {"fingerprint", record->fingerprint},
                         {"library", library_key(*record)},
                         {"episodes", shared.training},
                         {"held_out", shared.held_out},
                         {"seed", experiment.data_seed},
                         {"image_size", experiment.image_size},
                         {"wrist_camera", experiment.wrist_camera}};
    demos.counts = shared;
    demos.key = content_key(demos.description);
    demos.path = cache / "demos" / (task + "-" + demos.key + ".hdf5");
    data_key_of[task] = demos.key;
    plan.demos.push_back(std::move(demos));
  }
  // Without suites, one implicit suite of every task; its keys are those of the
  // tables recorded before suites existed.
  std::vector<ExperimentSuite> suites = experiment.suites;
  if (suites.empty()) suites.push_back({"", "", experiment.tasks});
  for (const auto& variant : experiment.variants) {
    const PluginRecord* record = plugins.find(PluginKind::policy, variant.policy);
    const std::string library = library_key(*record);
    const DemoCounts demos = row_demo_counts(experiment, variant);
    for (const auto& suite : suites) {
      nlohmann::json data_keys = nlohmann::json::array();
      for (const auto& task : suite.tasks) data_keys.push_back(data_key_of.at(task));
      // A row on the whole shared set is keyed by the set alone, as before rows had counts.
      if (demos != shared) data_keys = {{"sets", data_keys}, {"first", {demos.training, demos.held_out}}};
      nlohmann::json evaluation = {
          {"tasks", suite.tasks}, {"noise_seeds", experiment.noise_seeds}, {"shifts", experiment.shifts}};
      if (variant.evaluation.temporal_ensemble) evaluation["temporal_ensemble"] = *variant.evaluation.temporal_ensemble;
      for (std::int64_t seed : experiment.training_seeds) {
        CellPlan cell;
        cell.variant = variant.id;
        cell.label = variant.label;
        cell.policy = variant.policy;
        cell.suite = suite.id;
        cell.tasks = suite.tasks;
        cell.training_seed = seed;
        cell.fingerprint = record->fingerprint;
        cell.config = variant.config;
        cell.demos = demos;
        cell.evaluation = variant.evaluation;
        if (record->schema.find("train.seed") != nullptr) cell.config.set("train.seed", seed, "training seed of the cell");
        cell.checkpoint_key = content_key({{"policy", variant.policy},
                                           {"fingerprint", cell.fingerprint},
                                           {"library", library},
                                           {"training_seed", seed},
                                           {"config", to_json(cell.config)},
                                           {"data", data_keys}});
        cell.cell_key = content_key({{"checkpoint", cell.checkpoint_key}, {"evaluation", evaluation}});
        const std::string stem =
            variant.id + (suite.id.empty() ? "" : "-" + suite.id) + "-s" + std::to_string(seed) + "-" + cell.cell_key;
        cell.checkpoint = cache / "checkpoints" / (variant.policy + "-" + cell.checkpoint_key);
        cell.result = cache / "cells" / (stem + ".json");
        cell.log = cache / "logs" / (stem + ".log");
        plan.cells.push_back(std::move(cell));
      }
    }
  }
  return plan;
}

const CellPlan& find_cell(const PipelinePlan& plan, const std::string& variant, const std::string& suite,
                          std::int64_t training_seed) {
  std::string known;
  for (const auto& cell : plan.cells) {
    if (cell.variant == variant && cell.suite == suite && cell.training_seed == training_seed) return cell;
    known += (known.empty() ? "" : ", ") + cell.name();
  }
  throw std::invalid_argument("experiment '" + plan.experiment.name + "' has no cell " +
                              cell_name(variant, suite, training_seed) + " (cells: " + known + ")");
}

std::string cell_result_problem(const nlohmann::json& result, const std::string& cell_key) {
  if (result.is_discarded()) return "not valid JSON";
  if (!result.is_object() || !result.contains("data") || !result["data"].is_object() ||
      !result["data"].contains("cell") || !result["data"]["cell"].is_object()) {
    return "not a cell result (no data.cell)";
  }
  const nlohmann::json& cell = result["data"]["cell"];
  if (!cell.contains("cell_key") || !cell["cell_key"].is_string()) return "no data.cell.cell_key";
  if (cell["cell_key"] != cell_key) return "its key is " + cell["cell_key"].get<std::string>() + ", not " + cell_key;
  if (!result["data"].contains("episodes") || !result["data"]["episodes"].is_array()) return "no episodes";
  return "";
}

bool cached_cell_finished(const CellPlan& cell) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(cell.result, ec)) return false;
  const std::string problem =
      cell_result_problem(nlohmann::json::parse(read_file_bytes(cell.result), nullptr, false), cell.cell_key);
  if (problem.empty()) return true;
  std::filesystem::path aside = cell.result;
  aside += ".corrupt";
  std::filesystem::rename(cell.result, aside, ec);
  std::cerr << "cell " << cell.name() << ": cached result " << cell.result.string() << " is unusable (" << problem
            << "); " << (ec ? "could not move it aside (" + ec.message() + ")" : "moved aside to " + aside.string())
            << "; the cell is computed again\n";
  return false;
}

CellRunOutcome run_cell(const PipelinePlan& plan, const CellPlan& cell, const PluginRegistry& plugins,
                        const std::string& command) {
  if (cached_cell_finished(cell)) return CellRunOutcome::finished_before;
  const FileLock lock(cell.result, [&](long holder) {
    std::cerr << "cell " << cell.name() << " is being computed by process " << holder << "; waiting for it\n";
  });
  if (cached_cell_finished(cell)) return CellRunOutcome::finished_by_another_process;
  RunContext context;
  context.command = command;
  context.config = to_json(cell.config);
  context.seeds = {{"training", cell.training_seed}, {"noise", plan.experiment.noise_seeds}};
  std::vector<std::filesystem::path> files;
  for (const auto& demos : plan.demos) {
    if (std::find(cell.tasks.begin(), cell.tasks.end(), demos.task) == cell.tasks.end()) continue;
    if (!std::filesystem::exists(demos.path)) {
      throw std::runtime_error("cell " + cell.name() + ": demo set " + demos.path.string() +
                               " does not exist; 'gambench run' collects it first");
    }
    files.push_back(demos.path);
  }
  nlohmann::json train = {{"checkpoint_key", cell.checkpoint_key}};
  {
    // Cells of other experiments may share this checkpoint: one trains, the rest wait.
    const FileLock checkpoint_lock(cell.checkpoint, [&](long holder) {
      std::cerr << "cell " << cell.name() << ": checkpoint " << cell.checkpoint.string()
                << " is being trained by process " << holder << "; waiting\n";
    });
    if (std::filesystem::exists(cell.checkpoint / kCheckpointRecord)) {
      train["reused"] = true;
      std::cerr << "cell " << cell.name() << ": reusing checkpoint " << cell.checkpoint.string() << "\n";
    } else {
      std::filesystem::create_directories(cell.checkpoint.parent_path());
      ConsoleProgress progress;
      DemoSelection selection;
      if (cell.demos != plan.demos.front().counts) {
        selection.training = static_cast<std::size_t>(cell.demos.training);
        selection.held_out = static_cast<std::size_t>(cell.demos.held_out);
      }
      const TrainedCheckpoint trained =
          train_checkpoint(plugins, cell.policy, cell.config, files, cell.checkpoint, command, progress, false, selection);
      train["reused"] = false;
      train["seconds"] = trained.seconds;
    }
  }
  check_checkpoint(cell.checkpoint, cell.policy, "cell " + cell.name() + " checkpoint " + cell.checkpoint.string());
  {
    std::ifstream in(cell.checkpoint / kCheckpointRecord);
    nlohmann::json host_record = nlohmann::json::parse(in, nullptr, false);
    if (!host_record.is_discarded()) {
      train["metrics"] = host_record.value("metrics", nlohmann::json::object());
      train["train_wall_seconds"] = host_record["context"].value("wall_seconds", 0.0);
    }
  }
  const auto policy = load_trained_policy(plugins, cell.policy, cell.checkpoint);
  EvaluationRequest request;
  request.tasks = cell.tasks;
  request.noise_seeds = plan.experiment.noise_seeds;
  request.temporal_ensemble = cell.evaluation.temporal_ensemble;
  request.shifts.clear();
  for (const auto& shift : plan.experiment.shifts) request.shifts.push_back(parse_shift(shift));
  // The cell key fixes the evaluation, so a journal under it always resumes.
  JournalSettings journal;
  journal.path = journal_path_for(cell.result);
  journal.header = {{"cell_key", cell.cell_key}};
  journal.resume = true;
  journal.how_to_continue = "a rerun continues after them";
  JournalledEvaluation evaluation(journal, plan.experiment.limits);
  if (evaluation.finished_before() > 0) {
    std::cerr << "cell " << cell.name() << ": resuming after " << evaluation.finished_before()
              << " finished episode(s) in " << evaluation.journal()->path().string() << "\n";
  }
  const auto start = std::chrono::steady_clock::now();
  const auto records = evaluation.run(plugins, *policy, request);
  nlohmann::json episodes = nlohmann::json::array();
  for (const auto& record : records) episodes.push_back(to_json(record));
  context.end = std::chrono::system_clock::now();
  std::filesystem::create_directories(cell.result.parent_path());
  write_json_result(cell.result, context,
                    {{"experiment", plan.experiment.name},
                     {"smoke", plan.experiment.smoke},
                     {"cell",
                      {{"variant", cell.variant},
                       {"label", cell.label},
                       {"policy", cell.policy},
                       {"suite", cell.suite},
                       {"training_seed", cell.training_seed},
                       {"cell_key", cell.cell_key}}},
                     {"train", train},
                     {"evaluation_seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()},
                     {"episodes", episodes}});
  evaluation.remove_journal();
  return CellRunOutcome::computed;
}

nlohmann::json experiment_description(const PipelinePlan& plan) {
  const Experiment& e = plan.experiment;
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& v : e.variants) {
    rows.push_back({{"id", v.id},
                    {"label", v.label},
                    {"policy", v.policy},
                    {"reference", v.reference},
                    {"config", to_json(v.config)},
                    {"paper", v.paper}});
    if (v.data.any()) {
      const DemoCounts counts = row_demo_counts(e, v);
      rows.back()["data"] = {{"demos_per_task", counts.training}, {"held_out_demos_per_task", counts.held_out}};
    }
    if (v.evaluation.temporal_ensemble) rows.back()["evaluation"] = {{"temporal_ensemble", *v.evaluation.temporal_ensemble}};
  }
  nlohmann::json suites = nlohmann::json::array();
  for (const auto& s : e.suites) suites.push_back({{"id", s.id}, {"label", s.label}, {"tasks", s.tasks}});
  nlohmann::json cells = nlohmann::json::array();
  for (const auto& c : plan.cells) {
    cells.push_back({{"variant", c.variant},
                     {"suite", c.suite},
                     {"training_seed", c.training_seed},
                     {"cell_key", c.cell_key},
                     {"file", "cells/" + c.result.filename().string()},
                     {"finished", std::filesystem::exists(c.result)}});
  }
  nlohmann::json demos = nlohmann::json::array();
  for (const auto& d : plan.demos) demos.push_back({{"key", d.key}, {"description", d.description}});
  nlohmann::json claims = nlohmann::json::array();
  for (const auto& c : e.claims) {
    claims.push_back({{"text", c.text}, {"better", c.better}, {"worse", c.worse}, {"suite", c.suite}});
    if (c.entropy_above) claims.back()["entropy_above"] = *c.entropy_above;
    if (!c.gap_shrinks_to.empty()) claims.back()["gap_shrinks_to"] = c.gap_shrinks_to;
  }
  return {{"name", e.name},
          {"key_scheme", kContentKeyScheme},
          {"title", e.title},
          {"question", e.question},
          {"claims", claims},
          {"source", e.source.string()},
          {"smoke", e.smoke},
          {"tasks", e.tasks},
          {"suites", suites},
          {"shifts", e.shifts},
          {"reference", e.reference},
          {"observation", e.observation},
          {"training_seeds", e.training_seeds},
          {"noise_seeds", e.noise_seeds},
          {"demos_per_task", e.demos_per_task},
          {"held_out_demos_per_task", e.held_out_demos_per_task},
          {"data_seed", e.data_seed},
          {"demos", demos},
          {"rows", rows},
          {"cells", cells}};
}

}  // namespace gambench::host
