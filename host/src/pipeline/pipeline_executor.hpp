// How `gambench run` gets its missing artefacts computed: the work a plan still
// needs, the command line each piece of it runs as (`gambench collect`, `gambench
// cell`), and the executors that run those commands: a local process pool, or a
// cluster scheduler. Every piece writes into the content-keyed cache, so an executor
// only has to run commands; which cells are finished is read back from the cache.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "config/scale_overrides.hpp"
#include "pipeline/pipeline.hpp"

namespace gambench::host {

// What a plan still needs: demo sets and cells not in the cache yet.
struct MissingWork {
  std::vector<const DemoSet*> demos;
  std::vector<const CellPlan*> cells;
};
MissingWork missing_work(const PipelinePlan& plan);

// Where a table is recorded part by part (`--results results/in-progress`).
inline constexpr const char* kInProgressFolder = "in-progress";

// The folders of recorded cell results beside the plan's own: <results root>/*/cells/
// and <results root>/*/*/cells/, sorted by path. For a results root named in-progress
// the search starts at its parent, so a table recorded aside also finds the cells of
// the finished tables (results/*/cells/) as well as its own.
std::vector<std::filesystem::path> recorded_cell_folders(const PipelinePlan& plan);

// The first of `recorded_folders` holding a file of the cell's name, or nothing.
std::optional<std::filesystem::path> recorded_copy(const std::vector<std::filesystem::path>& recorded_folders,
                                                   const CellPlan& cell);

// The finished cell results to look for a cell's twin in, listed once per run: the
// cache's cells/*.json, then each recorded folder's, each folder sorted by name.
std::vector<std::filesystem::path> finished_cell_files(const PipelinePlan& plan,
                                                       const std::vector<std::filesystem::path>& recorded_folders);

// The first of `finished_files` that is a cell of another variant id with this cell's
// key (`<id>-s<seed>-<key>.json`): the same policy, library, config, training seed,
// data and evaluation under another row's name, e.g. the reference row that several
// tables share.
std::optional<std::filesystem::path> same_key_result(const std::vector<std::filesystem::path>& finished_files,
                                                     const CellPlan& cell);

struct RestoredCells {
  std::size_t recorded = 0;  // copied byte for byte from a recorded file of the cell's name
  std::size_t shared = 0;    // copied from another variant's cell of the same key, relabelled
};

// Fills the cache with each cell result it lacks that is already computed: first a
// recorded copy of the same name, else a cell of the same key under another variant id
// (in the cache or recorded), whose episodes are this cell's: its variant, label and
// experiment are rewritten and `cell.same_as` names the source file. The name carries
// the cell's content key (plugin library bytes, config, seeds, data, evaluation), so a
// match is the same computation: a fresh clone resumes a committed table instead of
// retraining it, and a table that repeats another's row does not train or evaluate it
// again. A file that is not a JSON cell result is left where it is and named on stderr.
RestoredCells restore_recorded_cells(const PipelinePlan& plan);

// The command lines of a run's children: the same executable, plugin and task folders,
// experiment file and scale options, so every child plans the same experiment.
struct ChildInvocation {
  std::filesystem::path executable;
  std::vector<std::filesystem::path> plugin_dirs;   // absolute
  std::vector<std::filesystem::path> task_dirs;     // absolute
  std::filesystem::path experiment_file;            // absolute
  ScaleOverrides scale;                             // handed to each cell as --scale JSON

  std::vector<std::string> collect_argv(const PipelinePlan& plan, const DemoSet& demos) const;
  std::vector<std::string> cell_argv(const PipelinePlan& plan, const CellPlan& cell) const;
  // `gambench analyze` of a finished cell's checkpoint on the plan's tasks.
  std::vector<std::string> analyze_argv(const PipelinePlan& plan, const CellPlan& cell, std::int64_t noise_seeds,
                                        const std::filesystem::path& out) const;
};

// One piece of work that did not produce its artefact, and how that is known.
struct FailedWork {
  std::string name;        // "collect put_spoon", "gam/seed0"
  std::string how;         // "died of SIGSEGV (Segmentation fault)", "Slurm job 12_3 FAILED (exit 1:0)"
  std::filesystem::path log;
};

struct ExecutionResult {
  std::vector<FailedWork> failed;
  bool detached = false;  // submitted to a scheduler and not waited for
};

class PipelineExecutor {
 public:
  virtual ~PipelineExecutor() = default;
  virtual std::string name() const = 0;
  virtual ExecutionResult collect_demos(const PipelinePlan& plan, const std::vector<const DemoSet*>& demos) = 0;
  virtual ExecutionResult run_cells(const PipelinePlan& plan, const std::vector<const CellPlan*>& cells) = 0;
};

// Child processes on this machine, `jobs` at a time (the job pool). Demo sets are
// collected under their locks, which this process holds while its children run.
class LocalExecutor final : public PipelineExecutor {
 public:
  LocalExecutor(ChildInvocation invocation, int jobs) : invocation_(std::move(invocation)), jobs_(jobs) {}
  std::string name() const override { return "local"; }
  ExecutionResult collect_demos(const PipelinePlan& plan, const std::vector<const DemoSet*>& demos) override;
  ExecutionResult run_cells(const PipelinePlan& plan, const std::vector<const CellPlan*>& cells) override;

 private:
  ChildInvocation invocation_;
  int jobs_;
};

// Demo sets by one executor, cells by another (e.g. demos here, cells on a cluster).
class CombinedExecutor final : public PipelineExecutor {
 public:
  CombinedExecutor(PipelineExecutor& demos, PipelineExecutor& cells) : demos_(demos), cells_(cells) {}
  std::string name() const override { return cells_.name() + " (demo sets: " + demos_.name() + ")"; }
  ExecutionResult collect_demos(const PipelinePlan& plan, const std::vector<const DemoSet*>& demos) override {
    return demos_.collect_demos(plan, demos);
  }
  ExecutionResult run_cells(const PipelinePlan& plan, const std::vector<const CellPlan*>& cells) override {
    return cells_.run_cells(plan, cells);
  }

 private:
  PipelineExecutor& demos_;
  PipelineExecutor& cells_;
};

}  // namespace gambench::host
