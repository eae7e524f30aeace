// gambench expert: the scripted expert's success on each task's evaluation grid,
// repeated with several noise seeds, with Wilson intervals. Exit 1 if a task is below
// the 95% the benchmark needs to trust its demonstrations.
#include <iostream>

#include "cli/command.hpp"
#include "cli/text_columns.hpp"
#include "config/output_paths.hpp"
#include "evaluation/expert_check.hpp"
#include "files/run_metadata.hpp"
#include "report/result_tables.hpp"

namespace gambench::cli {
namespace {

struct ExpertOptions {
  std::vector<std::string> tasks;
  int noise_seeds = 4;
  std::vector<std::string> overrides;
  std::filesystem::path out;  // every episode's outcome, as JSON
  bool force = false;
};

int check_experts(const GlobalOptions& options, const ExpertOptions& expert) {
  host::RunContext context;
  const host::PluginRegistry registry = load_plugins(options);
  if (!expert.out.empty()) {
    host::check_output_path(expert.out, host::OutputKind::json_result, {}, expert.force, "--out " + expert.out.string());
  }
  nlohmann::json records = nlohmann::json::array();
  TextColumns table({"TASK", "SUCCESS", "GRASP", "STRICT", "ERRORS", "WALL"});
  bool all_trusted = true;
  for (const auto& name : host::resolve_task_names(registry, expert.tasks)) {
    host::ProgressLine progress = host::ProgressLine::on_stderr();
    const host::ExpertCheck check = host::check_expert(registry, name, expert.noise_seeds, expert.overrides, progress);
    records.insert(records.end(), check.episodes.begin(), check.episodes.end());
    const host::OutcomeTally& t = check.tally;
    table.add({name, host::format_rate_cell(t.success, t.n), host::format_rate_cell(t.grasp, t.n),
               host::format_rate_cell(t.strict, t.n), std::to_string(t.errors),
               std::to_string(static_cast<int>(check.wall_seconds)) + " s"});
    all_trusted = all_trusted && check.trusted();
  }
  std::cout << "Expert on each task's grid x " << expert.noise_seeds << " noise seeds (rate [Wilson 95%] (n), %)\n"
            << table.render();
  if (!all_trusted) {
    std::cout << "below " << host::kTrustedExpertPercent
              << "% on at least one task: demonstrations from it are not trustworthy\n";
  }
  if (!expert.out.empty()) {
    host::write_json_result(expert.out, context, {{"command", "gambench expert"}, {"episodes", records}});
  }
  return all_trusted ? kExitOk : kExitRunFailure;
}

}  // namespace

void add_expert_command(CLI::App& app, const GlobalOptions& options, Runner& run) {
  auto* command = app.add_subcommand("expert", "measure the scripted experts' success on the evaluation grids");
  auto expert = std::make_shared<ExpertOptions>();
  command->add_option("--task", expert->tasks, "task plugin name, or 'all' (repeatable)")->required();
  command->add_option("--noise-seeds", expert->noise_seeds, "repeat each grid with this many noise seeds")
      ->check(CLI::Range(1, 100));
  command->add_option("--set", expert->overrides, "task config override key=value (repeatable)");
  command->add_option("--out", expert->out, "JSON file for every episode's outcome");
  command->add_flag("--force", expert->force, "replace an --out file that is not a result file");
  command->callback([&options, &run, expert] { run = [&options, expert] { return check_experts(options, *expert); }; });
}

}  // namespace gambench::cli
