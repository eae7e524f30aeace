// gambench eval: a trained policy on a task's evaluation grid x noise seeds; prints
// success, grasp and strict success with Wilson intervals and, with --out, writes every
// episode's outcome with the run's context block.
#include <iostream>

#include "cli/command.hpp"
#include "cli/text_columns.hpp"
#include "core/config_loader.hpp"
#include "core/evaluation.hpp"
#include "core/result_tables.hpp"

namespace gambench::cli {
namespace {

struct EvalOptions {
  std::string policy;
  std::filesystem::path checkpoint;
  std::vector<std::string> tasks;
  int noise_seeds = 1;
  std::filesystem::path out;
  std::vector<std::string> task_overrides;
  std::string shift = "none";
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
  host::EvaluationRequest request;
  request.tasks = eval.tasks;
  for (std::int64_t s = 0; s < eval.noise_seeds; ++s) request.noise_seeds.push_back(s);
  try {
    request.shifts = {host::parse_shift(eval.shift)};
  } catch (const std::invalid_argument& e) {
    throw host::ConfigErrors({host::ConfigDiagnostic{"--shift", e.what()}});
  }
  request.task_overrides = eval.task_overrides;
  std::int64_t running_success = 0;
  const auto records = host::evaluate_policy(
      registry, *policy, request, [&](const host::EpisodeRecord& record, std::size_t done, std::size_t total) {
        running_success += record.outcome.success;
        if (!record.outcome.error.empty()) std::cerr << "\n" << record.task << ": " << record.outcome.error << "\n";
        std::cerr << "\r" << done << "/" << total << " episodes, " << running_success << " successes" << std::flush;
      });
  std::cerr << "\n";
  TextColumns table({"TASK", "SUCCESS", "GRASP", "STRICT", "FAILED EPISODES"});
  nlohmann::json episodes = nlohmann::json::array();
  for (const auto& name : eval.tasks) {
    std::int64_t n = 0, success = 0, grasp = 0, strict = 0, errors = 0;
    for (const auto& record : records) {
      if (record.task != name) continue;
      ++n;
      success += record.outcome.success;
      grasp += record.outcome.grasped;
      strict += record.outcome.success_strict;
      errors += !record.outcome.error.empty();
      episodes.push_back(host::to_json(record));
    }
    table.add({name, host::format_rate_cell(success, n), host::format_rate_cell(grasp, n),
               host::format_rate_cell(strict, n), std::to_string(errors)});
  }
  std::cout << "Policy '" << eval.policy << "' from " << eval.checkpoint.string() << ", grid x " << eval.noise_seeds
            << " noise seed(s) (rate [Wilson 95%] (n), %)\n"
            << table.render();
  if (!eval.out.empty()) {
    context.end = std::chrono::system_clock::now();
    context.command = "gambench eval --policy " + eval.policy + " --checkpoint " + eval.checkpoint.string();
    context.seeds = request.noise_seeds;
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
  command->add_option("--shift", eval_options->shift,
                      "evaluation shift kind[:magnitude]: none, visual, camera or dynamics (magnitude 0..1, default 1)");
  command->add_option("--set", eval_options->task_overrides, "task config override key=value (repeatable)");
  command->callback([&options, &run, eval_options] { run = [&options, eval_options] { return evaluate(options, *eval_options); }; });
}

}  // namespace gambench::cli
