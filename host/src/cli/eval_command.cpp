// gambench eval: a trained policy on a task's evaluation grid x noise seeds; prints
// success, grasp and strict success with Wilson intervals and, with --out, writes every
// episode's outcome with the run's context block.
#include <iostream>

#include "cli/command.hpp"
#include "cli/text_columns.hpp"
#include "core/config_loader.hpp"
#include "core/demo_file.hpp"
#include "core/result_tables.hpp"
#include "core/rollout.hpp"

namespace gambench::cli {
namespace {

struct EvalOptions {
  std::string policy;
  std::filesystem::path checkpoint;
  std::vector<std::string> tasks;
  int noise_seeds = 1;
  std::filesystem::path out;
  std::vector<std::string> task_overrides;
};

int evaluate(const GlobalOptions& options, const EvalOptions& eval) {
  host::RunContext context;
  const host::PluginRegistry registry = load_plugins(options);
  auto created = registry.create_policy(eval.policy);
  if (!created.ok()) throw host::ConfigErrors({{"--policy " + eval.policy, created.error().details}});
  auto policy = std::move(created).value();
  try {
    policy->load(eval.checkpoint.string());
  } catch (const std::exception& e) {
    throw host::ConfigErrors({{"--checkpoint " + eval.checkpoint.string(), e.what()}});
  }
  std::vector<std::int64_t> seeds;
  for (int s = 0; s < eval.noise_seeds; ++s) seeds.push_back(s);
  TextColumns table({"TASK", "SUCCESS", "GRASP", "STRICT", "FAILED EPISODES"});
  nlohmann::json episodes = nlohmann::json::array();
  for (const auto& name : eval.tasks) {
    auto task = host::make_task(registry, name, eval.task_overrides);
    const auto specs = host::evaluation_episodes(*task, seeds);
    std::int64_t success = 0, grasp = 0, strict = 0, errors = 0;
    for (std::size_t i = 0; i < specs.size(); ++i) {
      const auto outcome = host::run_policy_episode(*task, *policy, specs[i]);
      success += outcome.success;
      grasp += outcome.grasped;
      strict += outcome.success_strict;
      errors += !outcome.error.empty();
      if (!outcome.error.empty()) std::cerr << "\n" << name << " episode " << i << ": " << outcome.error << "\n";
      std::cerr << "\r" << name << ": " << (i + 1) << "/" << specs.size() << " episodes, " << success << " successes"
                << std::flush;
      episodes.push_back({{"task", name}, {"spec", nlohmann::json::parse(host::to_json(specs[i]))},
                          {"success", outcome.success}, {"success_strict", outcome.success_strict},
                          {"grasped", outcome.grasped}, {"steps", outcome.steps},
                          {"failure_reason", outcome.failure_reason}, {"error", outcome.error}});
    }
    std::cerr << "\n";
    const auto n = static_cast<std::int64_t>(specs.size());
    table.add({name, host::format_rate_cell(success, n), host::format_rate_cell(grasp, n),
               host::format_rate_cell(strict, n), std::to_string(errors)});
  }
  std::cout << "Policy '" << eval.policy << "' from " << eval.checkpoint.string() << ", grid x " << eval.noise_seeds
            << " noise seed(s) (rate [Wilson 95%] (n), %)\n"
            << table.render();
  if (!eval.out.empty()) {
    context.end = std::chrono::system_clock::now();
    context.command = "gambench eval --policy " + eval.policy + " --checkpoint " + eval.checkpoint.string();
    context.seeds = seeds;
    host::write_json_result(eval.out, context, {{"policy", eval.policy}, {"episodes", episodes}});
    std::cout << "wrote " << eval.out.string() << "\n";
  }
  return kExitOk;
}

}  // namespace

void add_eval_command(CLI::App& app, const GlobalOptions& options, Runner& run) {
  auto* command = app.add_subcommand("eval", "evaluate a trained policy on task grids");
  auto eval_options = std::make_shared<EvalOptions>();
  command->add_option("--policy", eval_options->policy, "policy plugin name")->required();
  command->add_option("--checkpoint", eval_options->checkpoint, "checkpoint directory from 'gambench train'")->required();
  command->add_option("--task", eval_options->tasks, "task plugin name (repeatable)")->required();
  command->add_option("--noise-seeds", eval_options->noise_seeds, "repeat each grid with this many noise seeds")
      ->check(CLI::Range(1, 100));
  command->add_option("--out", eval_options->out, "JSON file for every episode's outcome");
  command->add_option("--set", eval_options->task_overrides, "task config override key=value (repeatable)");
  command->callback([&options, &run, eval_options] { run = [&options, eval_options] { return evaluate(options, *eval_options); }; });
}

}  // namespace gambench::cli
