// gambench check: validate an experiment file against the loaded plugins and show
// the cells it expands to, or a task file and the grid it defines, without running
// anything.
#include <algorithm>
#include <iostream>

#include "cli/command.hpp"
#include "cli/text_columns.hpp"
#include "config/experiment.hpp"
#include "config/row_differences.hpp"
#include "config/task_file_check.hpp"
#include "pipeline/object_counts.hpp"
#include "pipeline/experiment_status.hpp"
#include "report/result_tables.hpp"

namespace gambench::cli {
namespace {

struct CheckOptions {
  std::filesystem::path file;
  bool smoke = false;
  std::vector<std::string> overrides;
  std::filesystem::path results;  // with --results: the recorded table's status too
};

// Whether results/<experiment>/ is what this build and the file would compute, and why not.
void print_recorded_status(const host::Experiment& experiment, const host::PluginRegistry& registry,
                           const std::filesystem::path& results_root) {
  const host::PipelinePlan plan = host::plan_pipeline(experiment, registry, ".gambench-cache", results_root);
  const host::ExperimentStatus status = host::experiment_status(plan, plan.results);
  std::cout << "\nstatus of " << plan.results.string() << ": " << status.summary() << "\n";
  for (const auto& cell : status.stale) {
    std::string causes;
    for (const auto& cause : cell.causes) causes += (causes.empty() ? "" : ", ") + cause;
    std::cout << "  " << cell.name << ": stale (" << causes << ")\n";
  }
  for (const auto& name : status.missing) std::cout << "  " << name << ": not recorded\n";
}

// The task, its objects, and every grid configuration's parameters.
int check_task(const GlobalOptions& options, const CheckOptions& check) {
  const host::PluginRegistry registry = load_plugins(options);
  const host::TaskFileReport report = host::check_task_file(registry, check.file);
  const TaskInfo& info = report.info;
  std::cout << check.file.string() << ": ok\n"
            << "task '" << info.name << "' (" << report.family << "): \"" << info.instruction << "\"; "
            << info.observation.objects.size() << " object(s); max_steps " << info.max_steps << " at "
            << info.control_hz << " Hz; " << report.grid.size() << " configurations:\n";
  std::vector<std::string> header = {"INDEX"};
  if (!report.grid.empty()) {
    for (const auto& p : report.grid.front().parameters) header.push_back(p.name);
  }
  TextColumns table(header);
  for (const auto& spec : report.grid) {
    std::vector<std::string> row = {std::to_string(spec.index)};
    for (const auto& p : spec.parameters) row.push_back(host::format_fixed(p.value, 3));
    table.add(row);
  }
  std::cout << table.render();
  if (report.registered != nullptr && report.registered->task_file != std::filesystem::absolute(check.file).lexically_normal()) {
    std::cout << "note: a task named '" << info.name << "' is already registered from "
              << report.registered->path.string() << "; this file would be refused as a duplicate\n";
  }
  return kExitOk;
}

int check_experiment(const GlobalOptions& options, const CheckOptions& check) {
  if (host::looks_like_task_file(check.file)) return check_task(options, check);
  const host::PluginRegistry registry = load_plugins(options);
  const host::Experiment experiment = host::load_experiment(check.file, registry, check.smoke, check.overrides);
  host::check_object_counts(experiment, registry);
  const std::size_t suites = std::max<std::size_t>(1, experiment.suites.size());
  const std::size_t cells = experiment.variants.size() * suites * experiment.training_seeds.size();
  std::cout << check.file.string() << ": ok" << (experiment.smoke ? " (smoke scale)" : "") << "\n"
            << "experiment '" << experiment.name << "': " << experiment.variants.size() << " variant(s) x "
            << (experiment.suites.empty() ? "" : std::to_string(suites) + " suite(s) x ")
            << experiment.training_seeds.size() << " training seed(s) = " << cells << " cell(s); "
            << experiment.tasks.size() << " task(s); " << experiment.noise_seeds.size()
            << " noise seed(s) per task grid; " << experiment.demos_per_task << " demos per task (+"
            << experiment.held_out_demos_per_task << " held out)";
  const host::DemoCounts shared = host::shared_demo_counts(experiment);
  if (shared != host::DemoCounts{experiment.demos_per_task, experiment.held_out_demos_per_task}) {
    std::cout << "; one shared set of " << shared.training << " (+" << shared.held_out
              << " held out) per task, whose first demos the rows with their own data train on";
  }
  std::cout << "; observation " << experiment.observation << "\n\n";
  TextColumns table({"VARIANT", "LABEL", "POLICY", "NON-DEFAULT CONFIG"});
  for (const auto& variant : experiment.variants) {
    std::string changed;
    for (const auto& entry : variant.config.entries()) {
      if (entry.origin == "default") continue;
      if (!changed.empty()) changed += "\n";
      changed += entry.name + " (" + entry.origin + ")";
    }
    table.add({variant.id + (variant.id == experiment.reference ? " *" : ""), variant.label, variant.policy,
               changed.empty() ? "-" : changed});
  }
  std::cout << table.render() << "* reference row\n";
  for (const auto& suite : experiment.suites) {
    std::cout << "suite " << suite.id << " (" << suite.label << "): one policy per variant and seed trains on "
              << suite.tasks.size() << " task(s)\n";
  }
  if (const auto& r = experiment.representation; !r.variants.empty()) {
    std::string variants;
    for (const auto& v : r.variants) variants += (variants.empty() ? "" : ", ") + v;
    std::cout << "representation analyses after the table: " << variants << " at training seed " << r.training_seed
              << ", each grid x " << r.noise_seeds << " noise seed(s)\n";
  }
  // What each row tests: its every difference from its reference row.
  std::cout << "\nEach row against its reference (default '" << experiment.reference << "'):\n";
  for (const auto& row : host::differences_from_reference(experiment)) {
    std::cout << "  " << row.variant << " against " << row.reference << ":";
    if (row.differences.empty()) {
      std::cout << " no difference (note: this row repeats its reference)\n";
      continue;
    }
    std::string only_reference, only_row;
    for (const auto& d : row.differences) {
      if (!d.row) {
        only_reference += (only_reference.empty() ? "" : ", ") + d.key;
      } else if (!d.reference) {
        only_row += (only_row.empty() ? "" : ", ") + d.key;
      }
    }
    const std::size_t factors = row.factors();
    std::cout << (factors == 1 ? " one factor" : " " + std::to_string(factors) + " factors") << "\n";
    for (const auto& d : row.differences) {
      if (d.reference && d.row) std::cout << "    " << d.key << ": " << *d.reference << " -> " << *d.row << "\n";
    }
    if (!only_reference.empty()) std::cout << "    keys only the reference's policy has: " << only_reference << "\n";
    if (!only_row.empty()) std::cout << "    keys only this row's policy has: " << only_row << "\n";
  }
  if (!check.results.empty()) print_recorded_status(experiment, registry, check.results);
  return kExitOk;
}

}  // namespace

void add_check_command(CLI::App& app, const GlobalOptions& options, Runner& run) {
  auto* command = app.add_subcommand(
      "check", "validate an experiment file and list the cells it expands to, or a task file and its grid");
  auto check = std::make_shared<CheckOptions>();
  command->add_option("file", check->file, "experiment or task TOML file")->required();
  command->add_flag("--smoke", check->smoke, "apply the file's [smoke] scale");
  command->add_option("--set", check->overrides, "key=value override for every variant's config (repeatable)");
  command->add_option("--results", check->results,
                      "also say whether RESULTS/<experiment>/ is current: every recorded cell's key is what this build "
                      "computes, or stale (which cells, and why), or incomplete");
  command->callback([&options, &run, check] { run = [&options, check] { return check_experiment(options, *check); }; });
}

}  // namespace gambench::cli
