// An experiment file: which policy variants to train (with which configs and seeds),
// on which demonstrations, evaluated on which tasks. One file per paper table.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <gambench/config.hpp>

#include "config/row_data.hpp"
#include "config/row_evaluation.hpp"
#include "plugin_loading/plugin_registry.hpp"
#include "process/time_limits.hpp"

namespace gambench::host {

struct ExperimentVariant {
  std::string id;      // row key, e.g. "gam_no_saf"
  std::string label;   // row label in tables, e.g. "w/o SAF"
  std::string policy;  // plugin name
  Config config;       // validated against the plugin's schema, overrides applied
  // The row this one is tested against: its own `reference`, else the experiment's;
  // empty for the experiment's reference row unless it names one.
  std::string reference;
  // The paper's success rate (%) of this row per column of the table, in column
  // order, shown beside ours; empty when the paper has no such row.
  std::vector<double> paper;
  DataOverride data;  // data = { demos_per_task = 200 }: the row's own counts (row_data.hpp)
  RowEvaluation evaluation;  // evaluation = { temporal_ensemble = 0.01 } (row_evaluation.hpp)
};

// [[suite]]: a group of tasks one policy trains on together, and evaluates on; the
// table's columns are then the suites, not the tasks (LIBERO trains once per suite).
struct ExperimentSuite {
  std::string id;     // part of the cell's name, e.g. "spatial"
  std::string label;  // column header, e.g. "Spatial"
  std::vector<std::string> tasks;
};

// How cells are submitted to Slurm ([slurm]; the --slurm-* options win). Empty or 0:
// the cluster's defaults.
struct SlurmSettings {
  std::string partition;
  std::string time;  // sbatch --time, e.g. "02:00:00"
  std::int64_t cpus = 0;  // --cpus-per-task
  std::string mem;   // --mem, e.g. "8G"
  std::vector<std::string> sbatch_args;  // passed to sbatch as they are
};

// A claim of the paper's that the table tests: the variant `better` solves more
// episodes than `worse` (paired over the same episodes, all columns pooled); or, with
// `entropy_above` instead of `worse`, the modes of `better`'s successful episodes have a
// normalised entropy above that bound (it keeps the demonstrated modes); or, with
// `gap_shrinks_to` beside `worse`, the gap from `better` down to `worse` is larger than
// the gap between that pair's rows (e.g. a baseline's lead at 50 demos against 200).
struct ExperimentClaim {
  std::string text;  // as the paper states it, e.g. "SAF and ALP together beat neither"
  std::string better, worse;  // variant ids; worse empty for an entropy claim
  std::string suite;  // only the episodes of this suite's tasks; empty: every column
  std::optional<double> entropy_above;
  std::vector<std::string> gap_shrinks_to;  // empty, or {better, worse} of the smaller gap
};

// [representation]: after the tables, `gambench analyze` on the checkpoints of these
// variants at one training seed, into results/<name>/representation/<variant>/.
struct RepresentationSettings {
  std::vector<std::string> variants;  // empty: no analysis
  std::int64_t training_seed = 0;
  std::int64_t noise_seeds = 1;  // each task's grid repeated this many times
};

struct Experiment {
  std::filesystem::path source;
  bool smoke = false;
  std::string name;
  std::string title;
  std::string question;  // what the table asks, for the results summary
  std::vector<ExperimentClaim> claims;  // [[claim]]
  std::vector<std::string> tasks;  // every suite's tasks, in suite order, when suites are given
  // Empty: one policy per variant and seed trains on every task, and the columns are
  // the tasks. Otherwise one cell per variant, suite and seed.
  std::vector<ExperimentSuite> suites;
  std::string reference;    // variant id the rows are compared with unless they name their own
  std::string observation;  // "rgb" or "state"
  std::vector<std::int64_t> training_seeds;
  std::vector<std::int64_t> noise_seeds;
  std::vector<std::string> shifts;  // "none", "visual", "camera:0.5", ...
  std::int64_t demos_per_task = 0;
  std::int64_t held_out_demos_per_task = 0;  // collected after the training demos, kept out of training
  std::int64_t data_seed = 0;
  // [data] demos_per_task as the file gives it, before --smoke or --demos: the rows'
  // own counts scale with demos_per_task against it.
  std::int64_t written_demos_per_task = 0;
  std::int64_t image_size = 0;  // frames recorded in the demos (rgb experiments)
  bool wrist_camera = false;    // the demos also record the gripper camera's frames
  std::vector<ExperimentVariant> variants;
  TimeLimits limits;  // [limits]: per plugin call, episode and cell
  SlurmSettings slurm;  // [slurm]
  RepresentationSettings representation;  // [representation]
};

// Parses and checks an experiment file against the loaded plugins. `overrides` are
// "key=value" assignments applied to every variant's config after the file's own
// (and, with smoke, after the file's [smoke] set); the experiment's observation mode is
// set in every variant whose policy has an "observation" key. Throws ConfigErrors listing every
// problem with file:line:column.
Experiment load_experiment(const std::filesystem::path& path, const PluginRegistry& plugins, bool smoke,
                           const std::vector<std::string>& overrides);

}  // namespace gambench::host
