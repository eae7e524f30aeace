// gambench run / cell / report: the experiment pipeline's options. `run` hands the
// plan to an executor (child processes here, or a Slurm array) and writes the tables;
// `cell` computes one cell; `report` rebuilds the tables from a results directory.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include "cli/command.hpp"
#include "config/config_loader.hpp"
#include "config/scale_overrides.hpp"
#include "files/run_metadata.hpp"
#include "pipeline/object_counts.hpp"
#include "pipeline/experiment_run.hpp"
#include "pipeline/experiment_status.hpp"
#include "pipeline/pipeline.hpp"
#include "pipeline/representation_run.hpp"
#include "pipeline/slurm_executor.hpp"
#include "report/report.hpp"
#include "report/result_tables.hpp"
#include "report/results_summary.hpp"

namespace gambench::cli {
namespace {

namespace fs = std::filesystem;

struct PipelineOptions {
  fs::path file;
  // A run that cannot afford the full size says so in its tables, which print the
  // demos and seeds used.
  host::ScaleOverrides scale;
  std::string scale_json;  // gambench cell --scale: what `run` hands its children
  fs::path cache = ".gambench-cache";
  fs::path results = "results";
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string variant;
  std::string suite;  // gambench cell --suite, in an experiment with [[suite]] tables
  std::int64_t training_seed = 0;
  bool from_cache = false;  // write the tables from finished cells only; run nothing
  std::string executor = "local";
  bool detach = false, demos_locally = false;
  std::optional<std::string> slurm_partition, slurm_time, slurm_mem;
  std::optional<std::int64_t> slurm_cpus;
  std::vector<std::string> sbatch_args;
  bool list = false;               // gambench cell --list
  bool training_seed_given = false;
};

fs::path self_executable() { return fs::read_symlink("/proc/self/exe"); }

host::PipelinePlan plan_of(const GlobalOptions& global, const PipelineOptions& options,
                           host::PluginRegistry& registry) {
  registry = load_plugins(global);
  host::Experiment experiment = host::load_experiment_at_scale(options.file, registry, options.scale);
  host::check_object_counts(experiment, registry);
  if (options.slurm_partition) experiment.slurm.partition = *options.slurm_partition;
  if (options.slurm_time) experiment.slurm.time = *options.slurm_time;
  if (options.slurm_cpus) experiment.slurm.cpus = *options.slurm_cpus;
  if (options.slurm_mem) experiment.slurm.mem = *options.slurm_mem;
  experiment.slurm.sbatch_args.insert(experiment.slurm.sbatch_args.end(), options.sbatch_args.begin(),
                                      options.sbatch_args.end());
  return host::plan_pipeline(experiment, registry, fs::absolute(options.cache), options.results);
}

std::string command_line(const PipelineOptions& o, const char* verb) {
  const std::string scale = host::describe_scale(o.scale);
  return std::string("gambench ") + verb + " " + o.file.string() + (scale.empty() ? "" : " " + scale);
}

host::ChildInvocation invocation_of(const GlobalOptions& global, const PipelineOptions& options,
                                   const host::PipelinePlan& plan) {
  host::ChildInvocation invocation;
  invocation.executable = self_executable();
  for (const auto& dir : global.plugin_dirs) invocation.plugin_dirs.push_back(fs::absolute(dir));
  for (const auto& dir : global.task_dirs) invocation.task_dirs.push_back(fs::absolute(dir));
  invocation.experiment_file = host::snapshot_experiment_file(options.file, plan.cache);
  invocation.scale = options.scale;
  return invocation;
}

// The tables are the results; figures that could not be drawn are a warning, not a failure.
void print_pages_outcome(const host::PagesOutcome& pages) {
  (pages.written ? std::cout : std::cerr) << (pages.written ? "" : "warning: ") << pages.message << "\n";
}

int run_pipeline(const GlobalOptions& global, const PipelineOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  host::PluginRegistry registry;
  const host::PipelinePlan plan = plan_of(global, options, registry);
  std::unique_ptr<host::PipelineExecutor> executor;
  host::LocalExecutor local(invocation_of(global, options, plan), options.jobs);
  if (options.executor == "slurm") {
    executor = std::make_unique<host::SlurmExecutor>(invocation_of(global, options, plan), plan.experiment.slurm,
                                                     options.detach);
  }
  // Demo sets can be collected here while the cells go to the cluster.
  std::optional<host::CombinedExecutor> combined;
  host::PipelineExecutor* chosen = &local;
  if (executor) {
    chosen = executor.get();
    if (options.demos_locally) chosen = &combined.emplace(local, *executor);
  }
  const host::ChildInvocation children = invocation_of(global, options, plan);
  const host::RunOutcome outcome =
      host::run_experiment(plan, *chosen, {command_line(options, "run"), options.from_cache, options.jobs, &children});
  if (outcome.detached) return kExitOk;
  std::cout << outcome.report.markdown << "\nwrote " << (plan.results / "table.md").string()
            << ", table.csv, episodes.jsonl.gz, report.json (" << outcome.report.cells_found << "/"
            << outcome.report.cells_expected << " cells, "
            << host::format_minutes(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()) << ")\n";
  print_pages_outcome(outcome.pages);
  for (const auto& variant : outcome.representation.analysed) {
    std::cout << "wrote " << (plan.results / "representation" / variant).string() << "/ (gambench analyze)\n";
  }
  for (const auto& problem : outcome.representation.problems) std::cerr << "warning: representation: " << problem << "\n";
  if (outcome.failures > 0) {
    std::cerr << outcome.failures
              << " piece(s) of work failed; the table lists missing cells. A second run retries only them.\n";
    return kExitRunFailure;
  }
  return kExitOk;
}

int list_cells(const GlobalOptions& global, const PipelineOptions& options) {
  host::PluginRegistry registry;
  const host::PipelinePlan plan = plan_of(global, options, registry);
  const std::vector<fs::path> recorded_folders = host::recorded_cell_folders(plan);
  const std::vector<fs::path> finished_files = host::finished_cell_files(plan, recorded_folders);
  for (const auto& cell : plan.cells) {
    std::cout << cell.variant << " " << (cell.suite.empty() ? "" : cell.suite + " ") << cell.training_seed << " ";
    if (host::cached_cell_finished(cell)) {
      std::cout << "finished\n";
    } else if (const auto recorded = host::recorded_copy(recorded_folders, cell)) {
      std::cout << "recorded " << recorded->string() << "\n";
    } else if (const auto twin = host::same_key_result(finished_files, cell)) {
      std::cout << "same-as " << twin->string() << "\n";
    } else {
      std::cout << "missing\n";
    }
  }
  return kExitOk;
}

int run_single_cell(const GlobalOptions& global, PipelineOptions options) {
  if (!options.scale_json.empty()) {
    if (!options.scale.empty()) {
      throw host::ConfigErrors({host::ConfigDiagnostic{"--scale", "give the scale as --scale or as flags, not both"}});
    }
    options.scale = host::parse_scale_overrides(options.scale_json, "--scale");
  }
  if (options.list) return list_cells(global, options);
  if (options.variant.empty() || !options.training_seed_given) {
    throw host::ConfigErrors({host::ConfigDiagnostic{"gambench cell", "give --variant ID and --training-seed S (or --list)"}});
  }
  host::PluginRegistry registry;
  const host::PipelinePlan plan = plan_of(global, options, registry);
  const host::CellPlan* cell = nullptr;
  try {
    cell = &host::find_cell(plan, options.variant, options.suite, options.training_seed);
  } catch (const std::invalid_argument& e) {
    throw host::ConfigErrors({host::ConfigDiagnostic{"--variant " + options.variant, e.what()}});
  }
  const host::CellRunOutcome outcome =
      host::run_cell(plan, *cell, registry,
                     command_line(options, "cell") + " --variant " + options.variant +
                         (options.suite.empty() ? "" : " --suite " + options.suite) + " --training-seed " +
                         std::to_string(options.training_seed));
  std::cout << (outcome == host::CellRunOutcome::computed            ? "wrote "
                : outcome == host::CellRunOutcome::finished_before  ? "already finished: "
                                                                    : "finished by another process: ")
            << cell->result.string() << "\n";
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
  print_pages_outcome(host::write_report_pages(results_dir));
  const host::RepresentationOutcome analyses = host::redraw_representation_analyses(results_dir);
  for (const auto& variant : analyses.analysed) {
    std::cout << "re-drew " << (results_dir / "representation" / variant).string() << " from its chunks.h5\n";
  }
  for (const auto& problem : analyses.problems) std::cerr << "warning: representation: " << problem << "\n";
  return analyses.problems.empty() ? kExitOk : kExitRunFailure;
}

int run_summary(const GlobalOptions& global, const fs::path& results_root) {
  const host::PluginRegistry registry = load_plugins(global);
  const host::ResultsSummary summary = host::write_results_summary(
      results_root, "gambench report --summary " + results_root.string(),
      [&registry](const fs::path& folder) { return host::table_status_line(folder, registry); });
  std::cout << summary.markdown << "\nwrote " << (results_root / "README.md").string() << " from "
            << summary.experiments << " experiment(s)\n";
  print_pages_outcome(host::write_results_index(results_root));
  return kExitOk;
}

void add_pipeline_options(CLI::App* command, PipelineOptions& o) {
  command->add_option("file", o.file, "experiment TOML file")->required()->check(CLI::ExistingFile);
  command->add_flag("--smoke", o.scale.smoke, "the file's [smoke] scale: minutes, not hours");
  command->add_option("--set", o.scale.settings, "key=value override for every variant's config (repeatable)");
  command->add_option("--cache", o.cache, "cache of demos, checkpoints and cell results (default .gambench-cache)");
  command->add_option("--demos-per-task", o.scale.demos_per_task, "override the file's demonstrations per task")
      ->check(CLI::Range(1, 100000));
  command->add_option("--training-seeds", o.scale.training_seeds, "override the training seeds, e.g. 0,1")
      ->delimiter(',');
  command->add_option("--noise-seeds", o.scale.noise_seeds, "override the evaluation noise seeds, e.g. 0")
      ->delimiter(',');
  command->add_option("--call-timeout", o.scale.call_seconds,
                      "seconds one policy.act() may take (default: the file's [limits] call_seconds, else 300)")
      ->check(CLI::PositiveNumber);
  command->add_option("--episode-timeout", o.scale.episode_seconds,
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
  run_command->add_option("--cell-timeout", run_options->scale.cell_seconds,
                          "seconds one cell may take before it is killed (default: [limits] cell_seconds, else "
                          "43200)")
      ->check(CLI::PositiveNumber);
  run_command->add_option("--executor", run_options->executor,
                          "where cells run: local (child processes, --jobs at a time) or slurm (one sbatch --array; "
                          "cache and results on a filesystem every node sees)")
      ->check(CLI::IsMember({"local", "slurm"}));
  run_command->add_flag("--detach", run_options->detach,
                        "with --executor slurm: submit the cells and return; --from-cache writes the tables later");
  run_command->add_flag("--demos-locally", run_options->demos_locally,
                        "with --executor slurm: collect the demo sets here instead of as a Slurm job");
  run_command->add_option("--slurm-partition", run_options->slurm_partition, "sbatch --partition ([slurm] partition)");
  run_command->add_option("--slurm-time", run_options->slurm_time, "sbatch --time of each cell ([slurm] time)");
  run_command->add_option("--slurm-cpus", run_options->slurm_cpus, "sbatch --cpus-per-task ([slurm] cpus)")
      ->check(CLI::Range(1, 1024));
  run_command->add_option("--slurm-mem", run_options->slurm_mem, "sbatch --mem ([slurm] mem)");
  run_command->add_option("--sbatch-arg", run_options->sbatch_args,
                          "a further sbatch argument, e.g. --sbatch-arg=--account=lab (repeatable; after [slurm] "
                          "sbatch_args)");
  run_command->add_flag("--from-cache", run_options->from_cache,
                        "write the tables from the cells already finished; run nothing (unfinished cells show as missing)");
  run_command->callback([&options, &run, run_options] {
    run = [&options, run_options] { return run_pipeline(options, *run_options); };
  });

  auto cell_options = std::make_shared<PipelineOptions>();
  auto* cell_command = app.add_subcommand("cell", "run one cell of an experiment (what 'run' starts per cell)");
  add_pipeline_options(cell_command, *cell_options);
  cell_command->add_option("--variant", cell_options->variant, "variant id");
  cell_command->add_option("--scale", cell_options->scale_json,
                           "the scale overrides as JSON, in place of the flags above (what 'run' passes its cells)");
  cell_command->add_option("--suite", cell_options->suite, "suite id of the cell (experiments with [[suite]] tables)");
  cell_command->add_option("--training-seed", cell_options->training_seed, "training seed of the cell")
      ->each([cell_options](const std::string&) { cell_options->training_seed_given = true; });
  cell_command->add_flag("--list", cell_options->list,
                         "print the experiment's cells, one per line: variant, suite (if any), training seed, and finished, recorded PATH, "
                         "same-as PATH or missing (the unit any scheduler can run)");
  cell_command->callback([&options, &run, cell_options] {
    run = [&options, cell_options] { return run_single_cell(options, *cell_options); };
  });

  struct ReportOptions {
    fs::path dir;
    bool summary = false;
  };
  auto report_options = std::make_shared<ReportOptions>();
  auto* report_command = app.add_subcommand(
      "report", "rebuild an experiment's tables from its results directory, or with --summary write the summary of "
                "every experiment under a results folder");
  report_command->add_option("results_dir", report_options->dir, "e.g. results/ablation (with --summary: results)")
      ->required();
  report_command->add_flag("--summary", report_options->summary,
                           "write RESULTS_DIR/README.md: each experiment's question, size, rows, status (current, stale, "
                           "incomplete) and the paper's claims "
                           "it tests, with p-values and verdicts");
  report_command->callback([&options, &run, report_options] {
    run = [&options, report_options] {
      return report_options->summary ? run_summary(options, report_options->dir) : run_report(report_options->dir);
    };
  });
}

}  // namespace gambench::cli
