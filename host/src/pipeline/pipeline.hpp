// The experiment pipeline: an experiment expands to demo sets and cells
// (variant x training seed); each artefact lives in the cache under a key that hashes
// everything that determines it (plugin name, build fingerprint and the plugin
// library's bytes, config, seeds, data keys), so a finished artefact is never
// recomputed, and a rebuilt plugin or another config never reuses a stale one.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/experiment.hpp"
#include "report/cell_name.hpp"
#include "plugin_loading/plugin_registry.hpp"

namespace gambench::host {

// 16 hex digits of FNV-1a over the JSON's canonical text (keys sorted).
std::string content_key(const nlohmann::json& description);

// Names the hash content_key uses; experiment.json records it, so a table keyed by
// another hash is known to be stale for that reason alone. (Before 2026-12-21 the keys
// used FNV-1a's prime with a wrong offset basis; those tables record no scheme.)
inline constexpr const char* kContentKeyScheme = "fnv1a-64";

// A copy of the experiment file in cache/experiments/, named by its content, for the
// cells a run starts: a cell reads the file again, and a file edited while the run is
// going (a new row, another seed) must not change the cells already planned, or make
// them fail with keys an older binary cannot read. Returns the copy's absolute path.
std::filesystem::path snapshot_experiment_file(const std::filesystem::path& file, const std::filesystem::path& cache);

struct DemoSet {
  std::string task;
  std::string key;
  std::filesystem::path path;  // <cache>/demos/<task>-<key>.hdf5
  DemoCounts counts;  // the most demos any row uses, held-out ones after the training ones
  nlohmann::json description;  // what the key hashes
};

struct CellPlan {
  std::string variant;  // variant id
  std::string label;
  std::string policy;
  std::string suite;  // [[suite]] id; empty when the experiment has no suites
  std::vector<std::string> tasks;  // trained on and evaluated on: the suite's, or every task
  std::int64_t training_seed = 0;
  Config config;  // the variant's config with train.seed = training_seed
  // What it trains and is measured on: the first of each task's shared demo set, or the
  // whole set when they equal its counts.
  DemoCounts demos;
  RowEvaluation evaluation;  // the row's own evaluation settings (part of the cell key when set)
  std::string fingerprint;  // the policy plugin's build fingerprint, part of both keys
  std::string checkpoint_key, cell_key;
  std::filesystem::path checkpoint;  // <cache>/checkpoints/<policy>-<key>/
  std::filesystem::path result;      // <cache>/cells/<variant>[-<suite>]-s<seed>-<key>.json
  std::filesystem::path log;         // <cache>/logs/<variant>[-<suite>]-s<seed>-<key>.log
  std::string name() const { return cell_name(variant, suite, training_seed); }
};

struct PipelinePlan {
  Experiment experiment;
  std::filesystem::path cache;
  std::vector<DemoSet> demos;  // one per task, in the experiment's task order
  std::vector<CellPlan> cells;  // variant-major, then training seed
  std::filesystem::path results;  // results/<name>/ (results/<name>-smoke/ at --smoke)
};

PipelinePlan plan_pipeline(const Experiment& experiment, const PluginRegistry& plugins,
                           const std::filesystem::path& cache, const std::filesystem::path& results_root);

// Throws std::invalid_argument naming the known cells when none matches. `suite` is
// empty in an experiment without suites.
const CellPlan& find_cell(const PipelinePlan& plan, const std::string& variant, const std::string& suite,
                          std::int64_t training_seed);

// Whether the cache holds the cell's finished result: the file exists, parses, and
// carries the cell's own key. A file that does not (truncated by a full disk or a
// killed copy, or another cell's) is named on stderr, moved aside to FILE.corrupt and
// counted as not finished, so the cell is computed again instead of stopping the run.
bool cached_cell_finished(const CellPlan& cell);

// Why `result` (a parsed cell file) is not a result of `cell_key`, or "" when it is.
std::string cell_result_problem(const nlohmann::json& result, const std::string& cell_key);

enum class CellRunOutcome { computed, finished_before, finished_by_another_process };

// One cell in this process: trains (or reuses) the checkpoint, evaluates it on every
// task (of its suite) x shift x noise seed, and writes the cell result JSON atomically. The cell is
// computed under its lock: a process that finds another computing it waits, then
// uses its result. Every demo set must exist. Throws with the failing step named.
CellRunOutcome run_cell(const PipelinePlan& plan, const CellPlan& cell, const PluginRegistry& plugins,
                        const std::string& command);

// The experiment's description written beside its tables: rows, columns, seeds,
// data, and each cell's key and status; `report` needs nothing else.
nlohmann::json experiment_description(const PipelinePlan& plan);

}  // namespace gambench::host
