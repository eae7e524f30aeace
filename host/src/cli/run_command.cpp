// gambench run / cell / report: the experiment pipeline. `run` collects
// the missing demo sets and runs the missing cells as child processes of
// `gambench cell`, then writes the tables; `report` rebuilds them from a results
// directory alone.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <unistd.h>

#include "cli/command.hpp"
#include "core/atomic_file.hpp"
#include "core/config_loader.hpp"
#include "core/file_lock.hpp"
#include "core/job_pool.hpp"
#include "core/output_paths.hpp"
#include "core/pipeline.hpp"
#include "core/report.hpp"
#include "core/run_metadata.hpp"

namespace gambench::cli {
namespace {

namespace fs = std::filesystem;

struct PipelineOptions {
  fs::path file;
  bool smoke = false;
  std::vector<std::string> overrides;
  fs::path cache = ".gambench-cache";
  fs::path results = "results";
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string variant;
  std::int64_t training_seed = 0;
  // Scale overrides (0 / empty: the file's): a run that cannot afford the full size
  // says so in its tables, which print the demos and seeds used.
  std::int64_t demos_per_task = 0;
  std::vector<std::int64_t> training_seeds, noise_seeds;
  bool from_cache = false;  // write the tables from finished cells only; run nothing
  // Time limits given on the command line (else the file's [limits]).
  std::optional<double> call_timeout, episode_timeout, cell_timeout;
};

fs::path self_executable() { return fs::read_symlink("/proc/self/exe"); }

// The arguments every child needs to see the same plugins, experiment and scale.
std::vector<std::string> child_prefix(const GlobalOptions& global) {
  std::vector<std::string> argv{self_executable().string()};
  for (const auto& dir : global.plugin_dirs) {
    argv.push_back("--plugin-dir");
    argv.push_back(fs::absolute(dir).string());
  }
  return argv;
}

host::PipelinePlan plan_of(const GlobalOptions& global, const PipelineOptions& options,
                           host::PluginRegistry& registry) {
  registry = load_plugins(global);
  host::Experiment experiment = host::load_experiment(options.file, registry, options.smoke, options.overrides);
  if (options.demos_per_task > 0) experiment.demos_per_task = options.demos_per_task;
  if (!options.training_seeds.empty()) experiment.training_seeds = options.training_seeds;
  if (!options.noise_seeds.empty()) experiment.noise_seeds = options.noise_seeds;
  if (options.call_timeout) experiment.limits.call_seconds = *options.call_timeout;
  if (options.episode_timeout) experiment.limits.episode_seconds = *options.episode_timeout;
  if (options.cell_timeout) experiment.limits.cell_seconds = *options.cell_timeout;
  return host::plan_pipeline(experiment, registry, fs::absolute(options.cache), options.results);
}

std::string minutes(double seconds) {
  const int s = static_cast<int>(seconds);
  return std::to_string(s / 60) + "m" + (s % 60 < 10 ? "0" : "") + std::to_string(s % 60) + "s";
}

// The options a child `gambench cell` needs to plan the same experiment.
std::vector<std::string> scale_arguments(const PipelineOptions& o) {
  std::vector<std::string> args;
  if (o.smoke) args.push_back("--smoke");
  for (const auto& s : o.overrides) {
    args.push_back("--set");
    args.push_back(s);
  }
  if (o.demos_per_task > 0) {
    args.push_back("--demos-per-task");
    args.push_back(std::to_string(o.demos_per_task));
  }
  for (auto [flag, seeds] : {std::pair{"--training-seeds", &o.training_seeds}, std::pair{"--noise-seeds", &o.noise_seeds}}) {
    if (seeds->empty()) continue;
    std::string list;
    for (auto seed : *seeds) list += (list.empty() ? "" : ",") + std::to_string(seed);
    args.push_back(flag);
    args.push_back(list);
  }
  for (auto [flag, value] : {std::pair{"--call-timeout", &o.call_timeout}, std::pair{"--episode-timeout", &o.episode_timeout}}) {
    if (!*value) continue;
    std::ostringstream text;
    text << **value;
    args.push_back(flag);
    args.push_back(text.str());
  }
  return args;
}

std::string command_line(const PipelineOptions& o, const char* verb) {
  std::string text = std::string("gambench ") + verb + " " + o.file.string();
  for (const auto& a : scale_arguments(o)) text += " " + a;
  return text;
}

int run_pipeline(const GlobalOptions& global, const PipelineOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  host::PluginRegistry registry;
  const host::PipelinePlan plan = plan_of(global, options, registry);
  const host::Experiment& e = plan.experiment;
  std::cerr << "experiment '" << e.name << "'" << (e.smoke ? " (smoke)" : "") << ": " << plan.cells.size()
            << " cells, " << e.tasks.size() << " tasks, cache " << plan.cache.string() << ", " << options.jobs
            << " jobs\n";
  // The commit is stamped at build time: results from a dirty build cannot be traced
  // to code. Said before hours of work, not only in the tables' footer.
  if (host::git_dirty()) {
    std::cerr << "warning: this gambench was built from commit " << host::git_commit()
              << " with uncommitted changes; the tables will say '(dirty)'. Commit, rebuild and rerun for "
                 "results that name their code.\n";
  }

  // 1. Demo sets, one child `gambench collect` per missing task. This process holds
  // each set's lock while its child collects, so a second run waits instead of
  // collecting it again.
  std::vector<host::Job> collect;
  std::vector<host::FileLock> demo_locks;
  for (const auto& demos : plan.demos) {
    if (fs::exists(demos.path) || options.from_cache) continue;
    demo_locks.emplace_back(demos.path, [&](long holder) {
      std::cerr << "demo set " << demos.path.string() << " is being collected by process " << holder << "; waiting\n";
    });
    if (fs::exists(demos.path)) continue;
    auto argv = child_prefix(global);
    for (const std::string& a :
         {std::string("collect"), std::string("--task"), demos.task, std::string("--episodes"),
          std::to_string(e.demos_per_task), std::string("--seed"), std::to_string(e.data_seed),
          std::string("--image-size"), std::to_string(e.image_size), std::string("--out"), demos.path.string()}) {
      argv.push_back(a);
    }
    collect.push_back({"collect " + demos.task, argv, plan.cache / "logs" / (demos.task + "-" + demos.key + ".log")});
  }
  if (!collect.empty()) {
    fs::create_directories(plan.cache / "demos");
    std::cerr << "collecting " << collect.size() << " demo set(s) of " << e.demos_per_task << " demos\n";
    for (const auto& result : host::run_jobs(collect, options.jobs, {})) {
      if (!result.ok()) {
        for (const auto& job : collect) {
          if (job.name != result.name) continue;
          std::cerr << result.name << " failed: " << host::describe_failure(result, job) << ", log "
                    << job.log.string() << ":\n"
                    << host::tail_of(job.log, 8);
        }
        std::cerr << "no cell can run without its demonstrations\n";
        return kExitRunFailure;
      }
    }
  }
  demo_locks.clear();

  // 2. Cells not finished yet.
  std::vector<host::Job> cells;
  std::size_t cached = 0;
  for (const auto& cell : plan.cells) {
    if (fs::exists(cell.result)) {
      ++cached;
      continue;
    }
    if (options.from_cache) continue;
    auto argv = child_prefix(global);
    for (const std::string& a : {std::string("cell"), fs::absolute(options.file).string(), std::string("--variant"),
                                 cell.variant, std::string("--training-seed"), std::to_string(cell.training_seed),
                                 std::string("--cache"), plan.cache.string()}) {
      argv.push_back(a);
    }
    for (const auto& a : scale_arguments(options)) argv.push_back(a);
    cells.push_back({cell.name(), argv, cell.log, e.limits.cell_seconds});
  }
  std::cerr << cached << "/" << plan.cells.size() << " cells already finished (cache)\n";
  const bool tty = isatty(STDERR_FILENO);
  std::vector<host::JobResult> results = host::run_jobs(
      cells, options.jobs, [&](const std::vector<host::JobResult>& done, const std::vector<std::string>& running) {
        double busy = 0;
        for (const auto& r : done) busy += r.seconds;
        const std::size_t remaining = cells.size() - done.size();
        std::string line = "cells " + std::to_string(cached + done.size()) + "/" + std::to_string(plan.cells.size()) +
                           " done";
        if (!running.empty()) {
          line += ", running:";
          for (const auto& name : running) {
            line += " " + name;
            const auto job = std::find_if(cells.begin(), cells.end(), [&](const host::Job& j) { return j.name == name; });
            const std::string progress = job == cells.end() ? "" : host::progress_of(job->log);
            if (!progress.empty()) line += " (" + progress + ")";
          }
        }
        if (!done.empty() && remaining > 0) {
          line += ", eta " + minutes(busy / done.size() * remaining / std::max(options.jobs, 1));
        }
        std::cerr << (tty ? "\r" : "") << line << (tty ? "\033[K" : "\n") << std::flush;
      });
  if (tty) std::cerr << "\n";
  int failed = 0;
  for (const auto& r : results) {
    if (r.ok()) continue;
    ++failed;
    for (const auto& job : cells) {
      if (job.name != r.name) continue;
      std::cerr << "cell " << r.name << " failed: " << host::describe_failure(r, job) << ", log " << job.log.string()
                << ":\n"
                << host::tail_of(job.log, 8);
    }
  }

  // 3. Results: the experiment's description, its finished cells, and the tables.
  fs::create_directories(plan.results / "cells");
  std::set<fs::path> planned;
  for (const auto& cell : plan.cells) {
    planned.insert(cell.result.filename());
    if (fs::exists(cell.result)) {
      // Through a temporary: another run writing the same tables may be reading it.
      const fs::path target = plan.results / "cells" / cell.result.filename();
      const fs::path temporary = target.string() + ".tmp." + std::to_string(::getpid());
      fs::copy_file(cell.result, temporary, fs::copy_options::overwrite_existing);
      host::rename_into_place(temporary, target);
    }
  }
  // Cells of an earlier plan (another scale or config) do not belong with these tables;
  // the cache still holds them.
  for (const auto& entry : fs::directory_iterator(plan.results / "cells")) {
    if (entry.path().extension() == ".json" && !planned.contains(entry.path().filename())) fs::remove(entry.path());
  }
  nlohmann::json description = host::experiment_description(plan);
  description["run_wall_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  description["jobs"] = options.jobs;
  host::write_file_atomically(plan.results / "experiment.json", description.dump(2) + "\n");
  const host::ReportSummary report = host::write_report(plan.results, command_line(options, "run"));
  std::cout << report.markdown << "\nwrote " << (plan.results / "table.md").string() << ", table.csv, episodes.jsonl, "
            << "report.json (" << report.cells_found << "/" << report.cells_expected << " cells, "
            << minutes(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()) << ")\n";
  if (failed > 0) {
    std::cerr << failed << " cell(s) failed; the table lists them as missing. A second run retries only them.\n";
    return kExitRunFailure;
  }
  return kExitOk;
}

int run_single_cell(const GlobalOptions& global, const PipelineOptions& options) {
  host::PluginRegistry registry;
  const host::PipelinePlan plan = plan_of(global, options, registry);
  const host::CellPlan* cell = nullptr;
  try {
    cell = &host::find_cell(plan, options.variant, options.training_seed);
  } catch (const std::invalid_argument& e) {
    throw host::ConfigErrors({host::ConfigDiagnostic{"--variant " + options.variant, e.what()}});
  }
  if (fs::exists(cell->result)) {
    std::cout << "cell " << cell->name() << " already finished: " << cell->result.string() << "\n";
    return kExitOk;
  }
  // One process computes a cell; another run of the same experiment waits, then finds it.
  const host::FileLock lock(cell->result, [&](long holder) {
    std::cerr << "cell " << cell->name() << " is being computed by process " << holder << "; waiting for it\n";
  });
  if (fs::exists(cell->result)) {
    std::cout << "cell " << cell->name() << " finished by another process: " << cell->result.string() << "\n";
    return kExitOk;
  }
  host::run_cell(plan, *cell, registry,
                 command_line(options, "cell") + " --variant " + options.variant + " --training-seed " +
                     std::to_string(options.training_seed));
  std::cout << "wrote " << cell->result.string() << "\n";
  return kExitOk;
}

int run_report(const fs::path& results_dir) {
  if (!fs::exists(results_dir / "experiment.json")) {
    throw host::ConfigErrors({host::ConfigDiagnostic{
        results_dir.string(), "not a results directory (no experiment.json); 'gambench run' writes one"}});
  }
  const host::ReportSummary report = host::write_report(results_dir, "gambench report " + results_dir.string());
  std::cout << report.markdown << "\nwrote " << (results_dir / "table.md").string() << " from " << report.cells_found
            << "/" << report.cells_expected << " cells\n";
  return kExitOk;
}

void add_pipeline_options(CLI::App* command, PipelineOptions& o) {
  command->add_option("file", o.file, "experiment TOML file")->required()->check(CLI::ExistingFile);
  command->add_flag("--smoke", o.smoke, "the file's [smoke] scale: minutes, not hours");
  command->add_option("--set", o.overrides, "key=value override for every variant's config (repeatable)");
  command->add_option("--cache", o.cache, "cache of demos, checkpoints and cell results (default .gambench-cache)");
  command->add_option("--demos-per-task", o.demos_per_task, "override the file's demonstrations per task")
      ->check(CLI::Range(1, 100000));
  command->add_option("--training-seeds", o.training_seeds, "override the training seeds, e.g. 0,1")->delimiter(',');
  command->add_option("--noise-seeds", o.noise_seeds, "override the evaluation noise seeds, e.g. 0")->delimiter(',');
  command->add_option("--call-timeout", o.call_timeout,
                      "seconds one policy.act() may take (default: the file's [limits] call_seconds, else 300)")
      ->check(CLI::PositiveNumber);
  command->add_option("--episode-timeout", o.episode_timeout,
                      "seconds one episode may take (default: [limits] episode_seconds, else 1800)")
      ->check(CLI::PositiveNumber);
}

}  // namespace

void add_pipeline_commands(CLI::App& app, const GlobalOptions& options, Runner& run) {
  auto run_options = std::make_shared<PipelineOptions>();
  auto* run_command = app.add_subcommand("run", "run an experiment: demos, cells (train + evaluate), tables");
  add_pipeline_options(run_command, *run_options);
  run_command->add_option("--jobs", run_options->jobs, "cells run at once as child processes (default: cores)")
      ->check(CLI::Range(1, 256));
  run_command->add_option("--results", run_options->results, "where results/<experiment>/ goes (default results)");
  run_command->add_option("--cell-timeout", run_options->cell_timeout,
                          "seconds one cell may take before it is killed (default: [limits] cell_seconds, else "
                          "43200)")
      ->check(CLI::PositiveNumber);
  run_command->add_flag("--from-cache", run_options->from_cache,
                        "write the tables from the cells already finished; run nothing (unfinished cells show as missing)");
  run_command->callback([&options, &run, run_options] {
    run = [&options, run_options] { return run_pipeline(options, *run_options); };
  });

  auto cell_options = std::make_shared<PipelineOptions>();
  auto* cell_command = app.add_subcommand("cell", "run one cell of an experiment (what 'run' starts per cell)");
  add_pipeline_options(cell_command, *cell_options);
  cell_command->add_option("--variant", cell_options->variant, "variant id")->required();
  cell_command->add_option("--training-seed", cell_options->training_seed, "training seed of the cell")->required();
  cell_command->callback([&options, &run, cell_options] {
    run = [&options, cell_options] { return run_single_cell(options, *cell_options); };
  });

  auto report_dir = std::make_shared<fs::path>();
  auto* report_command = app.add_subcommand("report", "rebuild an experiment's tables from its results directory");
  report_command->add_option("results_dir", *report_dir, "e.g. results/ablation")->required();
  report_command->callback([&run, report_dir] { run = [report_dir] { return run_report(*report_dir); }; });
}

}  // namespace gambench::cli
