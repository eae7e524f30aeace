// gambench expert: the scripted expert's success on each task's evaluation grid,
// repeated with several noise seeds, with Wilson intervals. Exit 1 if a task is below
// the 95% the benchmark needs to trust its demonstrations.
#include <chrono>
#include <iostream>

#include "cli/command.hpp"
#include "cli/text_columns.hpp"
#include "core/evaluation.hpp"
#include "core/output_paths.hpp"
#include "core/result_tables.hpp"
#include "core/rollout.hpp"
#include "core/progress_line.hpp"

namespace gambench::cli {
namespace {

struct ExpertOptions {
  std::vector<std::string> tasks;
  int noise_seeds = 4;
  std::vector<std::string> overrides;
  std::filesystem::path out;  // every episode's outcome, as JSON
  bool force = false;
};

std::vector<std::string> resolve_tasks(const host::PluginRegistry& registry, const std::vector<std::string>& asked) {
  std::vector<std::string> tasks;
  for (const auto& name : asked) {
    if (name == "all") {
      for (const auto& record : registry.plugins()) {
        if (record.kind == PluginKind::task) tasks.push_back(record.name);
      }
    } else {
      tasks.push_back(name);
    }
  }
  return tasks;
}

int check_experts(const GlobalOptions& options, const ExpertOptions& expert) {
  host::RunContext context;
  const host::PluginRegistry registry = load_plugins(options);
  if (!expert.out.empty()) {
    host::check_output_path(expert.out, host::OutputKind::json_result, {}, expert.force, "--out " + expert.out.string());
  }
  nlohmann::json records = nlohmann::json::array();
  std::vector<std::int64_t> seeds;
  for (int s = 0; s < expert.noise_seeds; ++s) seeds.push_back(s);
  TextColumns table({"TASK", "SUCCESS", "GRASP", "STRICT", "ERRORS", "WALL"});
  bool all_good = true;
  for (const auto& name : resolve_tasks(registry, expert.tasks)) {
    auto task = host::make_task(registry, name, expert.overrides);
    const auto episodes = host::evaluation_episodes(*task, seeds);
    std::int64_t success = 0, grasp = 0, strict = 0, errors = 0;
    const auto start = std::chrono::steady_clock::now();
    host::ProgressLine progress = host::ProgressLine::on_stderr();
    for (std::size_t i = 0; i < episodes.size(); ++i) {
      const auto outcome = host::run_expert_episode(*task, episodes[i], 1000 + i, nullptr);
      nlohmann::json record = host::to_json(host::EpisodeRecord{name, outcome});
      record["expert_seed"] = 1000 + i;
      record["strategy"] = outcome.strategy;
      record["speed_scale"] = outcome.speed_scale;
      records.push_back(std::move(record));
      success += outcome.success;
      grasp += outcome.grasped;
      strict += outcome.success_strict;
      if (!outcome.error.empty()) {
        ++errors;
        progress.note(name + " episode " + std::to_string(i) + ": " + outcome.error);
      } else if (!outcome.success) {
        progress.note(name + " --episode " + std::to_string(episodes[i].index) + " --seed " +
                      std::to_string(episodes[i].seed) + " --expert-seed " + std::to_string(1000 + i) + " (" +
                      outcome.strategy + "): " + outcome.failure_reason);
      }
      progress.update("expert " + name, i + 1, episodes.size(), "episodes");
    }
    progress.finish();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto n = static_cast<std::int64_t>(episodes.size());
    table.add({name, host::format_rate_cell(success, n), host::format_rate_cell(grasp, n),
               host::format_rate_cell(strict, n), std::to_string(errors), std::to_string(static_cast<int>(wall)) + " s"});
    all_good = all_good && success * 100 >= 95 * n;
  }
  std::cout << "Expert on each task's grid x " << expert.noise_seeds << " noise seeds (rate [Wilson 95%] (n), %)\n"
            << table.render();
  if (!all_good) std::cout << "below 95% on at least one task: demonstrations from it are not trustworthy\n";
  if (!expert.out.empty()) {
    host::write_json_result(expert.out, context, {{"command", "gambench expert"}, {"episodes", records}});
  }
  return all_good ? kExitOk : kExitRunFailure;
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
