#include "pipeline/pipeline_executor.hpp"

#include <algorithm>
#include <iostream>
#include <unistd.h>

#include <gambench/atomic_write.hpp>
#include "files/file_lock.hpp"
#include "pipeline/job_pool.hpp"
#include "report/result_tables.hpp"

namespace gambench::host {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> prefix(const ChildInvocation& invocation) {
  std::vector<std::string> argv{invocation.executable.string()};
  for (const auto& dir : invocation.plugin_dirs) {
    argv.push_back("--plugin-dir");
    argv.push_back(dir.string());
  }
  for (const auto& dir : invocation.task_dirs) {
    argv.push_back("--task-dir");
    argv.push_back(dir.string());
  }
  return argv;
}

}  // namespace

MissingWork missing_work(const PipelinePlan& plan) {
  MissingWork work;
  for (const auto& demos : plan.demos) {
    if (!fs::exists(demos.path)) work.demos.push_back(&demos);
  }
  for (const auto& cell : plan.cells) {
    if (!cached_cell_finished(cell)) work.cells.push_back(&cell);
  }
  return work;
}

namespace {

// <root>/<experiment>/cells/, or one level deeper for a run kept aside, e.g. with
// --results results/in-progress.
void add_cell_folders(const fs::path& root, std::vector<fs::path>& folders) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return;
  for (auto it = fs::recursive_directory_iterator(root, ec); it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (ec) break;
    if (!it->is_directory(ec)) continue;
    if (it->path().filename() == "cells") {
      folders.push_back(it->path());
      it.disable_recursion_pending();
    } else if (it.depth() >= 2) {
      it.disable_recursion_pending();
    }
  }
}

}  // namespace

std::vector<fs::path> recorded_cell_folders(const PipelinePlan& plan) {
  const fs::path results_root = plan.results.parent_path();
  std::vector<fs::path> folders;
  // A table recorded part by part into results/in-progress shares cells with the
  // finished tables beside it in results/ (a reference row, the same key).
  if (results_root.filename() == kInProgressFolder) {
    add_cell_folders(results_root.parent_path(), folders);
  } else {
    add_cell_folders(results_root, folders);
  }
  std::sort(folders.begin(), folders.end());
  return folders;
}

std::optional<fs::path> recorded_copy(const std::vector<fs::path>& recorded_folders, const CellPlan& cell) {
  std::error_code ec;
  for (const auto& folder : recorded_folders) {
    const fs::path copy = folder / cell.result.filename();
    if (fs::is_regular_file(copy, ec)) return copy;
  }
  return std::nullopt;
}

std::vector<fs::path> finished_cell_files(const PipelinePlan& plan, const std::vector<fs::path>& recorded_folders) {
  std::vector<fs::path> folders{plan.cache / "cells"};
  folders.insert(folders.end(), recorded_folders.begin(), recorded_folders.end());
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& folder : folders) {
    if (!fs::is_directory(folder, ec)) continue;
    const std::size_t first = files.size();
    for (const auto& entry : fs::directory_iterator(folder, ec)) {
      if (entry.path().extension() == ".json" && entry.is_regular_file(ec)) files.push_back(entry.path());
    }
    std::sort(files.begin() + static_cast<std::ptrdiff_t>(first), files.end());
  }
  return files;
}

std::optional<fs::path> same_key_result(const std::vector<fs::path>& finished_files, const CellPlan& cell) {
  const std::string suffix = "-s" + std::to_string(cell.training_seed) + "-" + cell.cell_key + ".json";
  const fs::path own_name = cell.result.filename();
  for (const auto& file : finished_files) {
    const std::string name = file.filename().string();
    if (file.filename() != own_name && name.size() > suffix.size() && name.ends_with(suffix)) return file;
  }
  return std::nullopt;
}

namespace {

// The cell result at `source`, of another variant with the same key, under `cell`'s
// name; nothing when `source` is not a cell result of that key.
std::optional<std::string> relabelled_result(const fs::path& source, const PipelinePlan& plan, const CellPlan& cell) {
  nlohmann::json result = nlohmann::json::parse(read_file_bytes(source), nullptr, false);
  if (!result.is_object() || !result.contains("data") || !result["data"].is_object()) return std::nullopt;
  nlohmann::json& data = result["data"];
  if (!data.contains("cell") || !data["cell"].is_object() || data["cell"].value("cell_key", "") != cell.cell_key) {
    return std::nullopt;
  }
  // A source that is itself a copy names the cell that was computed.
  if (!data["cell"].contains("same_as") || !data["cell"]["same_as"].is_string()) {
    data["cell"]["same_as"] = source.filename().string();
  }
  data["experiment"] = plan.experiment.name;
  data["cell"]["variant"] = cell.variant;
  data["cell"]["label"] = cell.label;
  return result.dump(2) + "\n";
}

}  // namespace

RestoredCells restore_recorded_cells(const PipelinePlan& plan) {
  const std::vector<fs::path> recorded_folders = recorded_cell_folders(plan);
  const std::vector<fs::path> finished_files = finished_cell_files(plan, recorded_folders);
  RestoredCells restored;
  for (const auto& cell : plan.cells) {
    if (cached_cell_finished(cell)) continue;
    if (const std::optional<fs::path> recorded = recorded_copy(recorded_folders, cell)) {
      const std::string contents = read_file_bytes(*recorded);
      const std::string problem = cell_result_problem(nlohmann::json::parse(contents, nullptr, false), cell.cell_key);
      if (problem.empty()) {
        fs::create_directories(cell.result.parent_path());
        write_file_atomically(cell.result, contents);
        ++restored.recorded;
        continue;
      }
      std::cerr << "warning: recorded cell " << recorded->string() << " is unusable (" << problem << "); not restored\n";
    }
    const std::optional<fs::path> twin = same_key_result(finished_files, cell);
    if (!twin) continue;
    const std::optional<std::string> relabelled = relabelled_result(*twin, plan, cell);
    if (!relabelled) {
      std::cerr << "warning: " << twin->string() << " is not a cell result of key " << cell.cell_key
                << "; not used for " << cell.name() << "\n";
      continue;
    }
    fs::create_directories(cell.result.parent_path());
    write_file_atomically(cell.result, *relabelled);
    ++restored.shared;
  }
  return restored;
}

std::vector<std::string> ChildInvocation::collect_argv(const PipelinePlan& plan, const DemoSet& demos) const {
  const Experiment& e = plan.experiment;
  auto argv = prefix(*this);
  for (const std::string& a :
       {std::string("collect"), std::string("--task"), demos.task, std::string("--episodes"),
        std::to_string(demos.counts.training), std::string("--held-out"), std::to_string(demos.counts.held_out),
        std::string("--seed"), std::to_string(e.data_seed),
        std::string("--image-size"), std::to_string(e.image_size), std::string("--out"), demos.path.string()}) {
    argv.push_back(a);
  }
  if (e.wrist_camera) {
    argv.push_back("--set");
    argv.push_back("wrist_camera=true");
  }
  return argv;
}

std::vector<std::string> ChildInvocation::cell_argv(const PipelinePlan& plan, const CellPlan& cell) const {
  auto argv = prefix(*this);
  for (const std::string& a : {std::string("cell"), experiment_file.string(), std::string("--variant"), cell.variant,
                               std::string("--training-seed"), std::to_string(cell.training_seed),
                               std::string("--cache"), plan.cache.string()}) {
    argv.push_back(a);
  }
  if (!cell.suite.empty()) {
    argv.push_back("--suite");
    argv.push_back(cell.suite);
  }
  if (!scale.empty()) argv.insert(argv.end(), {"--scale", scale_overrides_json(scale)});
  return argv;
}

std::vector<std::string> ChildInvocation::analyze_argv(const PipelinePlan& plan, const CellPlan& cell,
                                                      std::int64_t noise_seeds, const fs::path& out) const {
  auto argv = prefix(*this);
  for (const std::string& a : {std::string("analyze"), std::string("--policy"), cell.policy, std::string("--checkpoint"),
                               cell.checkpoint.string(), std::string("--noise-seeds"), std::to_string(noise_seeds),
                               std::string("--out"), out.string(), std::string("--force")}) {
    argv.push_back(a);
  }
  for (const auto& task : plan.experiment.tasks) argv.insert(argv.end(), {"--task", task});
  return argv;
}

namespace {

// One line per change (rewritten in place on a terminal): how many are done (and how
// many of those failed), what runs with its own progress, and when the rest should be done.
JobStatus progress_printer(const std::string& noun, std::size_t total, std::size_t finished_before,
                           const std::vector<Job>& jobs, int parallel, bool tty) {
  return [=, &jobs](const std::vector<JobResult>& done, const std::vector<std::string>& running) {
    double busy = 0;
    std::size_t failed = 0;
    for (const auto& r : done) busy += r.seconds, failed += r.ok() ? 0 : 1;
    const std::size_t remaining = jobs.size() - done.size();
    std::string line = noun + " " + std::to_string(finished_before + done.size()) + "/" + std::to_string(total) + " done";
    if (failed > 0) line += " (" + std::to_string(failed) + " failed: see each log)";
    if (!running.empty()) {
      line += ", running:";
      for (const auto& name : running) {
        line += " " + name;
        const auto job = std::find_if(jobs.begin(), jobs.end(), [&](const Job& j) { return j.name == name; });
        const std::string progress = job == jobs.end() ? "" : progress_of(*job);
        if (!progress.empty()) line += " (" + progress + ")";
      }
    }
    if (!done.empty() && remaining > 0) {
      line += ", eta " + format_minutes(busy / static_cast<double>(done.size()) * static_cast<double>(remaining) /
                                        std::max(parallel, 1));
    }
    std::cerr << (tty ? "\r" : "") << line << (tty ? "\033[K" : "\n") << std::flush;
  };
}

// Runs the jobs with a progress line; the failed ones, each with how it ended.
ExecutionResult run_with_progress(const std::vector<Job>& jobs, int parallel, const std::string& noun,
                                  std::size_t total, std::size_t finished_before) {
  const bool tty = isatty(STDERR_FILENO);
  const std::vector<JobResult> results =
      run_jobs(jobs, parallel, progress_printer(noun, total, finished_before, jobs, parallel, tty));
  if (tty) std::cerr << "\n";
  ExecutionResult result;
  for (const auto& done : results) {
    if (done.ok()) continue;
    for (const auto& job : jobs) {
      if (job.name == done.name) result.failed.push_back({done.name, describe_failure(done, job), job.log});
    }
  }
  return result;
}

}  // namespace

ExecutionResult LocalExecutor::collect_demos(const PipelinePlan& plan, const std::vector<const DemoSet*>& demos) {
  // This process holds each set's lock while its child collects, so a second run
  // waits instead of collecting it again.
  std::vector<Job> jobs;
  std::vector<FileLock> locks;
  for (const DemoSet* set : demos) {
    locks.emplace_back(set->path, [&](long holder) {
      std::cerr << "demo set " << set->path.string() << " is being collected by process " << holder << "; waiting\n";
    });
    if (fs::exists(set->path)) continue;
    jobs.push_back({"collect " + set->task, invocation_.collect_argv(plan, *set),
                    plan.cache / "logs" / (set->task + "-" + set->key + ".log")});
  }
  if (jobs.empty()) return {};
  fs::create_directories(plan.cache / "demos");
  const DemoCounts& counts = demos.front()->counts;
  std::cerr << "collecting " << jobs.size() << " demo set(s) of " << counts.training << " demos and "
            << counts.held_out << " held out\n";
  return run_with_progress(jobs, jobs_, "demo sets", jobs.size(), 0);
}

ExecutionResult LocalExecutor::run_cells(const PipelinePlan& plan, const std::vector<const CellPlan*>& cells) {
  std::vector<Job> jobs;
  for (const CellPlan* cell : cells) {
    jobs.push_back({cell->name(), invocation_.cell_argv(plan, *cell), cell->log, plan.experiment.limits.cell_seconds});
  }
  return run_with_progress(jobs, jobs_, "cells", plan.cells.size(), plan.cells.size() - cells.size());
}

}  // namespace gambench::host
