// Cells (and demo sets) as one Slurm job array each: every array task runs the same
// `gambench cell` (or `collect`) command a local run would, into the shared cache.
// The driver waits, showing cells done/total from the cache and squeue, and reads
// failed tasks' states from scontrol. Cache and results must be on a filesystem every
// node sees.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "config/experiment.hpp"
#include "pipeline/pipeline_executor.hpp"

namespace gambench::host {

// The batch script of an array whose task i runs commands[i] (each an argv, quoted
// for the shell); #SBATCH lines for the job name, array, log pattern and settings.
std::string slurm_array_script(const std::vector<std::vector<std::string>>& commands, const SlurmSettings& settings,
                               const std::string& job_name, const std::filesystem::path& log_pattern);

// A word quoted for bash: 'it'\''s'.
std::string shell_quote(const std::string& word);

// The array tasks still queued or running, from `squeue -h -r -o "%i %T"` output:
// task index -> state ("PENDING", "RUNNING", ...), for lines of job `job_id`.
std::map<int, std::string> parse_squeue(const std::string& output, const std::string& job_id);

struct SlurmTaskState {
  std::string state;      // "COMPLETED", "FAILED", "TIMEOUT", ...
  std::string exit_code;  // "1:0"
};
// Array tasks' final states from `scontrol -o show job JOB` output (one line a task).
std::map<int, SlurmTaskState> parse_scontrol_jobs(const std::string& output);

class SlurmExecutor final : public PipelineExecutor {
 public:
  SlurmExecutor(ChildInvocation invocation, SlurmSettings settings, bool detach, double poll_seconds = 2.0)
      : invocation_(std::move(invocation)), settings_(std::move(settings)), detach_(detach), poll_seconds_(poll_seconds) {}
  std::string name() const override { return "slurm"; }
  // Waited for even with detach: no cell can start without its demonstrations.
  ExecutionResult collect_demos(const PipelinePlan& plan, const std::vector<const DemoSet*>& demos) override;
  ExecutionResult run_cells(const PipelinePlan& plan, const std::vector<const CellPlan*>& cells) override;

 private:
  struct Array {
    std::string job_id;
    std::filesystem::path log_pattern;
  };
  Array submit(const PipelinePlan& plan, const std::string& what, const std::vector<std::vector<std::string>>& commands);
  // Until no task of the array is queued or running; `done()` counts finished units.
  void wait(const Array& array, std::size_t units, const std::function<std::size_t()>& done, const std::string& what);
  // For each task index whose artefact is missing: how it ended, and its log.
  std::vector<FailedWork> failures(const Array& array, const std::vector<std::pair<int, std::string>>& missing);

  ChildInvocation invocation_;
  SlurmSettings settings_;
  bool detach_;
  double poll_seconds_;
};

}  // namespace gambench::host
