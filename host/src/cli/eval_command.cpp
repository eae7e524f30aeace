// gambench eval: a trained policy on a task's evaluation grid x noise seeds; prints
// success, grasp and strict success with Wilson intervals and, with --out, writes every
// episode's outcome with the run's context block.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <optional>

#include "cli/command.hpp"
#include "cli/text_columns.hpp"
#include "config/config_loader.hpp"
#include "config/output_paths.hpp"
#include "evaluation/action_trace.hpp"
#include "evaluation/evaluation.hpp"
#include "evaluation/journalled_evaluation.hpp"
#include "evaluation/open_loop.hpp"
#include "evaluation/training_run.hpp"
#include "files/demo_file.hpp"
#include "report/result_tables.hpp"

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
  std::filesystem::path offline;
  std::filesystem::path trace;
  bool resume = false;
  bool force = false;
  std::optional<double> temporal_ensemble;
  host::TimeLimits limits;
};

// The mean errors of a group of compared actions as a table row.
std::vector<std::string> error_row(std::string label, const host::OpenLoopErrors& e) {
  return {std::move(label), std::to_string(e.count), host::format_fixed(100.0 * e.mean_position(), 2),
          host::format_fixed(e.mean_rotation(), 2), host::format_fixed(e.mean_gripper(), 2)};
}

int offline(Policy& policy, const EvalOptions& eval) {
  const Dataset data = host::read_demo_file(eval.offline);
  std::optional<host::ActionTraceWriter> trace;
  if (!eval.trace.empty()) trace.emplace(eval.trace, "--trace");
  host::OpenLoopObserver observer;
  if (trace) {
    observer = [&trace](std::size_t demo, const EpisodeSpec& spec, const host::PolicyStep& step,
                        const Action& demonstrated) { trace->write(demo, spec, step, &demonstrated); };
  }
  const host::OpenLoopResult result = host::evaluate_open_loop(policy, eval.policy, data, observer);
  if (result.all.count == 0) throw std::runtime_error(eval.offline.string() + ": no demonstration steps");
  if (trace) trace->finish();
  const host::OpenLoopErrors& all = result.all;
  std::cout << "Policy '" << eval.policy << "' open loop on " << data.demos.size() << " demos of "
            << eval.offline.string() << " (" << all.count << " actions): mean position error "
            << host::format_fixed(100.0 * all.mean_position(), 2) << " cm, rotation error "
            << host::format_fixed(all.mean_rotation(), 2) << " deg, gripper error "
            << host::format_fixed(all.mean_gripper(), 3) << "\n";
  TextColumns table({"CHUNK", "ACTIONS", "POSITION cm", "ROTATION deg", "GRIPPER"});
  for (std::size_t replan = 0; replan < result.by_start.size(); ++replan) {
    if (result.by_start[replan].count > 0) table.add(error_row(std::to_string(replan), result.by_start[replan]));
  }
  table.add(error_row("all", all));
  std::cout << table.render();
  return kExitOk;
}

// Which evaluation a journal belongs to: resuming another one would mix results.
nlohmann::json journal_header(const EvalOptions& eval, const host::EvaluationRequest& request) {
  nlohmann::json shifts = nlohmann::json::array();
  for (const auto& shift : request.shifts) shifts.push_back(host::shift_name(shift));
  nlohmann::json header = {{"command", "gambench eval"},
                             {"policy", eval.policy},
                             {"checkpoint", std::filesystem::absolute(eval.checkpoint).lexically_normal().string()},
                             {"checkpoint_record",
                              host::file_content_key({eval.checkpoint / host::kCheckpointRecord})},
                             {"tasks", request.tasks},
                             {"noise_seeds", request.noise_seeds},
                             {"shifts", shifts},
                             {"task_overrides", request.task_overrides}};
  if (request.temporal_ensemble) header["temporal_ensemble"] = *request.temporal_ensemble;
  return header;
}

int evaluate(const GlobalOptions& options, const EvalOptions& eval) {
  host::RunContext context;
  const host::PluginRegistry registry = load_plugins(options);
  host::check_checkpoint(eval.checkpoint, eval.policy, "--checkpoint " + eval.checkpoint.string());
  // Outputs are checked before the first episode, not after the last.
  if (!eval.out.empty()) {
    host::check_output_path(eval.out, host::OutputKind::json_result, {eval.checkpoint}, eval.force,
                            "--out " + eval.out.string());
  }
  if (!eval.trace.empty()) {
    host::check_output_path(eval.trace, host::OutputKind::json_lines, {eval.checkpoint, eval.offline}, eval.force,
                            "--trace " + eval.trace.string());
  }
  if (eval.resume && eval.out.empty()) {
    throw host::ConfigErrors({host::ConfigDiagnostic{"--resume", "needs --out: the finished episodes are kept in "
                                                                 "OUT.partial"}});
  }
  const auto policy = host::load_trained_policy(registry, eval.policy, eval.checkpoint);
  if (!eval.offline.empty()) return offline(*policy, eval);
  if (eval.tasks.empty()) throw host::ConfigErrors({host::ConfigDiagnostic{"gambench eval", "give --task T (repeatable) or --offline DEMOS.hdf5"}});
  host::EvaluationRequest request;
  request.tasks = eval.tasks;
  for (std::int64_t s = 0; s < eval.noise_seeds; ++s) request.noise_seeds.push_back(s);
  try {
    request.shifts = {host::parse_shift(eval.shift)};
  } catch (const std::invalid_argument& e) {
    throw host::ConfigErrors({host::ConfigDiagnostic{"--shift", e.what()}});
  }
  request.task_overrides = eval.task_overrides;
  request.temporal_ensemble = eval.temporal_ensemble;
  host::JournalledEvaluation evaluation(
      {.path = eval.out.empty() ? std::filesystem::path() : host::journal_path_for(eval.out),
       .header = journal_header(eval, request),
       .resume = eval.resume,
       .how_to_continue = "the same command with --resume runs the rest",
       .without_journal = "give --out FILE to keep finished episodes"},
      eval.limits);
  if (evaluation.finished_before() > 0) {
    std::cerr << "resuming: " << evaluation.finished_before() << " episode(s) already finished in "
              << evaluation.journal()->path().string() << "\n";
  }
  std::optional<host::ActionTraceWriter> trace;
  host::EvaluationStepObserver on_step;
  if (!eval.trace.empty()) {
    trace.emplace(eval.trace, "--trace");
    on_step = [&](std::size_t episode, const EpisodeSpec& spec, const host::PolicyStep& step) {
      trace->write(episode, spec, step);
    };
  }
  const auto records = evaluation.run(registry, *policy, request, on_step);
  if (trace) trace->finish();
  TextColumns table({"TASK", "SUCCESS", "GRASP", "STRICT", "FAILED EPISODES"});
  nlohmann::json episodes = nlohmann::json::array();
  for (const auto& name : eval.tasks) {
    host::OutcomeTally tally;
    for (const auto& record : records) {
      if (record.task != name) continue;
      tally.add(record.outcome);
      episodes.push_back(host::to_json(record));
    }
    table.add({name, host::format_rate_cell(tally.success, tally.n), host::format_rate_cell(tally.grasp, tally.n),
               host::format_rate_cell(tally.strict, tally.n), std::to_string(tally.errors)});
  }
  std::cout << "Policy '" << eval.policy << "' from " << eval.checkpoint.string() << ", grid x " << eval.noise_seeds
            << " noise seed(s) (rate [Wilson 95%] (n), %)\n"
            << table.render();
  if (!eval.out.empty()) {
    context.end = std::chrono::system_clock::now();
    context.command = "gambench eval --policy " + eval.policy + " --checkpoint " + eval.checkpoint.string();
    context.seeds = request.noise_seeds;
    host::write_json_result(eval.out, context, {{"policy", eval.policy}, {"episodes", episodes}});
    evaluation.remove_journal();
    std::cout << "wrote " << eval.out.string() << "\n";
  }
  if (trace) std::cout << "wrote " << eval.trace.string() << "\n";
  const auto unmeasured = host::tasks_without_a_measurement(records);
  for (const auto& [task, error] : unmeasured) {
    std::cerr << "gambench eval: every episode of task '" << task << "' failed with a plugin error, so it measured "
              << "nothing (first: " << error << ")\n";
  }
  return unmeasured.empty() ? kExitOk : kExitRunFailure;
}

}  // namespace

void add_eval_command(CLI::App& app, const GlobalOptions& options, Runner& run) {
  auto* command = app.add_subcommand("eval", "evaluate a trained policy on task grids");
  auto eval_options = std::make_shared<EvalOptions>();
  command->add_option("--policy", eval_options->policy, "policy plugin name")->required();
  command->add_option("--checkpoint", eval_options->checkpoint, "checkpoint directory from 'gambench train'")->required();
  auto* tasks = command->add_option("--task", eval_options->tasks, "task plugin name (repeatable)");
  command->add_option("--offline", eval_options->offline,
                      "instead of rollouts: open-loop action errors on the demos of this HDF5 file")
      ->check(CLI::ExistingFile)
      ->excludes(tasks);
  command->add_option("--noise-seeds", eval_options->noise_seeds, "repeat each grid with this many noise seeds")
      ->check(CLI::Range(1, 100));
  command->add_option("--out", eval_options->out, "JSON file for every episode's outcome");
  command->add_option("--trace", eval_options->trace,
                      "JSON-lines file of every executed action with the end-effector, gripper and object state "
                      "it was chosen from (episode numbers as in --out); with --offline, one line per compared action "
      "with the demo's action as \"demonstrated\" (episode = the demo's number in the file)");
  command->add_option("--shift", eval_options->shift,
                      "evaluation shift kind[:magnitude]: none, visual, camera or dynamics (magnitude 0..1, default 1)");
  command->add_option("--set", eval_options->task_overrides, "task config override key=value (repeatable)");
  command->add_option("--temporal-ensemble", eval_options->temporal_ensemble,
                      "ACT's temporal ensembling with weights exp(-M i): act() at every step, the overlapping "
                      "chunks averaged (ACT: M = 0.01)")
      ->check(CLI::NonNegativeNumber)
      ->excludes("--offline");
  command->add_flag("--resume", eval_options->resume,
                    "continue an evaluation that was interrupted: skip the episodes already in OUT.partial");
  command->add_flag("--force", eval_options->force, "replace an --out or --trace file that is not of its kind");
  add_time_limit_options(command, eval_options->limits);
  command->callback([&options, &run, eval_options] { run = [&options, eval_options] { return evaluate(options, *eval_options); }; });
}

}  // namespace gambench::cli
