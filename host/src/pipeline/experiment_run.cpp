#include "pipeline/experiment_run.hpp"

#include <chrono>
#include <iostream>
#include <set>

#include <gambench/atomic_write.hpp>
#include "files/run_metadata.hpp"
#include "pipeline/job_pool.hpp"
#include "report/result_tables.hpp"

namespace gambench::host {
namespace {

namespace fs = std::filesystem;

void report_failures(const std::vector<FailedWork>& failed, const std::string& what) {
  for (const auto& f : failed) {
    std::cerr << what << f.name << " failed: " << f.how << ", log " << f.log.string() << ":\n" << tail_of(f.log, 8);
  }
}

}  // namespace

RunOutcome run_experiment(const PipelinePlan& plan, PipelineExecutor& executor, const RunRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  const Experiment& e = plan.experiment;
  std::cerr << "experiment '" << e.name << "'" << (e.smoke ? " (smoke)" : "") << ": " << plan.cells.size()
            << " cells, " << e.tasks.size() << " tasks, cache " << plan.cache.string() << ", executor "
            << executor.name() << "\n";
  // The commit is stamped at build time: results from a dirty build cannot be traced
  // to code. Said before hours of work, not only in the tables' footer.
  if (git_dirty()) {
    std::cerr << "warning: this gambench was built from commit " << git_commit()
              << " with uncommitted changes; the tables will say '(dirty)'. Commit, rebuild and rerun for "
                 "results that name their code.\n";
  }
  RunOutcome outcome;
  const RestoredCells restored = restore_recorded_cells(plan);
  if (restored.recorded > 0) {
    std::cerr << restored.recorded << " cells restored from recorded results under "
              << plan.results.parent_path().string() << "\n";
  }
  if (restored.shared > 0) {
    std::cerr << restored.shared
              << " cells copied from finished cells of the same key under another variant id (same checkpoint, "
                 "same evaluation; cell.same_as names the source)\n";
  }
  if (!request.from_cache) {
    const MissingWork missing = missing_work(plan);
    if (!missing.demos.empty()) {
      const ExecutionResult collected = executor.collect_demos(plan, missing.demos);
      if (!collected.failed.empty()) {
        report_failures(collected.failed, "");
        std::cerr << "no cell can run without its demonstrations\n";
        outcome.failures = collected.failed.size();
        return outcome;
      }
    }
    std::cerr << plan.cells.size() - missing.cells.size() << "/" << plan.cells.size()
              << " cells already finished (cache)\n";
    if (!missing.cells.empty()) {
      const ExecutionResult ran = executor.run_cells(plan, missing.cells);
      if (ran.detached) {
        outcome.detached = true;
        return outcome;
      }
      report_failures(ran.failed, "cell ");
      outcome.failures = ran.failed.size();
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  outcome.report = collect_results(plan, seconds, request.jobs, request.command_line);
  outcome.pages = write_report_pages(plan.results);
  if (request.children != nullptr && !request.from_cache) {
    outcome.representation = run_representation_analyses(plan, *request.children);
  }
  outcome.complete = outcome.report.cells_found == outcome.report.cells_expected;
  return outcome;
}

ReportSummary collect_results(const PipelinePlan& plan, double run_seconds, int jobs, const std::string& command) {
  fs::create_directories(plan.results / "cells");
  std::set<fs::path> planned;
  for (const auto& cell : plan.cells) {
    planned.insert(cell.result.filename());
    if (cached_cell_finished(cell)) {
      // Atomically: another run writing the same tables may be reading it.
      write_file_atomically(plan.results / "cells" / cell.result.filename(), read_file_bytes(cell.result));
    }
  }
  // Cells of an earlier plan (another scale or config) do not belong with these tables;
  // the cache still holds them.
  for (const auto& entry : fs::directory_iterator(plan.results / "cells")) {
    if (entry.path().extension() == ".json" && !planned.contains(entry.path().filename())) fs::remove(entry.path());
  }
  nlohmann::json description = experiment_description(plan);
  description["run_wall_seconds"] = run_seconds;
  description["jobs"] = jobs;
  write_file_atomically(plan.results / "experiment.json", description.dump(2) + "\n");
  return write_report(plan.results, command);
}

}  // namespace gambench::host
