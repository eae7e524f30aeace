// gambench eval: a trained policy on a task's evaluation grid x noise seeds; prints
// success, grasp and strict success with Wilson intervals and, with --out, writes every
// episode's outcome with the run's context block.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <optional>

#include "cli/command.hpp"
#include "cli/text_columns.hpp"
#include "core/config_loader.hpp"
#include "core/demo_file.hpp"
#include "core/episode_journal.hpp"
#include "core/episode_watch.hpp"
#include "core/evaluation.hpp"
#include "core/output_paths.hpp"
#include "core/result_tables.hpp"
#include "core/training_run.hpp"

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
  host::TimeLimits limits;
};

nlohmann::json pose_json(const Vec3& position, const Vec3& rotation) {
  return {{"position", position}, {"rotation", rotation}};
}

nlohmann::json action_json(const Action& action) {
  return {{"position", action.position}, {"rotation", action.rotation}, {"gripper", action.gripper}};
}

// Every executed action of an evaluation as JSON lines, streamed to FILE.partial and
// renamed to FILE when the evaluation ends, so a killed run leaves no truncated FILE.
class TraceWriter final {
 public:
  explicit TraceWriter(std::filesystem::path path) : path_(std::move(path)), partial_(path_.string() + ".partial") {
    if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path());
    stream_.open(partial_);
    if (!stream_) throw host::ConfigErrors({host::ConfigDiagnostic{"--trace", "cannot write " + partial_.string()}});
  }

  // `demonstrated`: in open loop, the demo's action at this step, beside the policy's.
  void write(std::size_t episode, const EpisodeSpec& spec, const host::PolicyStep& step,
             const Action* demonstrated = nullptr) {
    nlohmann::json objects = nlohmann::json::array();
    for (const auto& object : step.observation->objects) {
      objects.push_back({{"name", object.name}, {"pose", pose_json(object.pose.position, object.pose.rotation)}});
    }
    const Proprio& proprio = step.observation->proprio;
    nlohmann::json line = {
        {"episode", episode},
        {"task", spec.task},
        {"grid_index", spec.index},
        {"seed", spec.seed},
        {"step", step.step},
        {"replan", step.replan},
        {"chunk_index", step.chunk_index},
        {"end_effector", pose_json(proprio.end_effector.position, proprio.end_effector.rotation)},
        {"gripper", proprio.gripper},
        {"objects", objects},
        {"action", action_json(*step.action)}};
    if (demonstrated != nullptr) line["demonstrated"] = action_json(*demonstrated);
    // Flushed per line: a crashing policy must not take the steps before it along.
    stream_ << line.dump() << '\n' << std::flush;
  }

  void finish() {
    stream_.close();
    if (!stream_) throw std::runtime_error("--trace: writing " + partial_.string() + " failed");
    host::rename_into_place(partial_, path_);
  }

 private:
  std::filesystem::path path_, partial_;
  std::ofstream stream_;
};

// Rotation angle between two rotation vectors, in degrees.
double angle_between(const Vec3& a, const Vec3& b) {
  auto matrix = [](const Vec3& r) {
    const double angle = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    std::array<double, 9> m{1, 0, 0, 0, 1, 0, 0, 0, 1};
    if (angle < 1e-12) return m;
    const double x = r[0] / angle, y = r[1] / angle, z = r[2] / angle, c = std::cos(angle), s = std::sin(angle),
                 t = 1 - c;
    return std::array<double, 9>{t * x * x + c,     t * x * y - s * z, t * x * z + s * y,
                                 t * x * y + s * z, t * y * y + c,     t * y * z - s * x,
                                 t * x * z - s * y, t * y * z + s * x, t * z * z + c};
  };
  const auto ma = matrix(a), mb = matrix(b);
  double trace = 0;  // trace(A^T B)
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) trace += ma[3 * j + i] * mb[3 * j + i];
  }
  return std::acos(std::clamp((trace - 1) / 2, -1.0, 1.0)) * 180.0 / M_PI;
}

// Open-loop errors of one group of executed actions.
struct OpenLoopErrors {
  double position = 0, rotation = 0, gripper = 0;
  std::int64_t count = 0;

  void add(const Action& predicted, const Action& demonstrated) {
    position += std::sqrt(std::pow(predicted.position[0] - demonstrated.position[0], 2) +
                          std::pow(predicted.position[1] - demonstrated.position[1], 2) +
                          std::pow(predicted.position[2] - demonstrated.position[2], 2));
    rotation += angle_between(predicted.rotation, demonstrated.rotation);
    gripper += std::abs(predicted.gripper - demonstrated.gripper);
    ++count;
  }
  std::vector<std::string> row(std::string label) const {
    const auto mean = [&](double sum, double scale) { return host::format_fixed(scale * sum / static_cast<double>(count), 2); };
    return {std::move(label), std::to_string(count), mean(position, 100.0), mean(rotation, 1.0), mean(gripper, 1.0)};
  }
};

// Open loop on the demos: the policy acts on each demo's recorded observations every
// execute-steps and its executed actions are compared with the demo's. The table splits
// the errors by the step the chunk starts at, since the first chunks, taken from the
// initial scene, decide where a closed-loop rollout goes.
int offline(Policy& policy, const EvalOptions& eval) {
  const Dataset data = host::read_demo_file(eval.offline);
  OpenLoopErrors all;
  std::vector<OpenLoopErrors> by_start;  // indexed by replan number
  std::optional<TraceWriter> trace;
  if (!eval.trace.empty()) trace.emplace(eval.trace);
  for (std::size_t d = 0; d < data.demos.size(); ++d) {
    const auto& demo = data.demos[d];
    policy.reset({demo.task, demo.instruction, demo.spec.seed, demo.control_hz, 0});
    std::size_t replan = 0;
    for (std::size_t t = 0; t < demo.observations.size();) {
      const ActionChunk chunk = policy.act(demo.observations[t]);
      if (chunk.empty()) throw std::runtime_error("policy '" + eval.policy + "' returned an empty chunk");
      if (by_start.size() <= replan) by_start.resize(replan + 1);
      for (std::size_t i = 0; i < chunk.size() && t + i < demo.actions.size(); ++i) {
        all.add(chunk[i], demo.actions[t + i]);
        by_start[replan].add(chunk[i], demo.actions[t + i]);
        if (trace) {
          const host::PolicyStep step{static_cast<int>(t + i), static_cast<int>(replan), i, &demo.observations[t],
                                      &chunk[i]};
          trace->write(d, demo.spec, step, &demo.actions[t + i]);
        }
      }
      t += chunk.size();
      ++replan;
    }
  }
  if (all.count == 0) throw std::runtime_error(eval.offline.string() + ": no demonstration steps");
  if (trace) trace->finish();
  std::cout << "Policy '" << eval.policy << "' open loop on " << data.demos.size() << " demos of "
            << eval.offline.string() << " (" << all.count << " actions): mean position error "
            << host::format_fixed(100.0 * all.position / static_cast<double>(all.count), 2) << " cm, rotation error "
            << host::format_fixed(all.rotation / static_cast<double>(all.count), 2) << " deg, gripper error "
            << host::format_fixed(all.gripper / static_cast<double>(all.count), 3) << "\n";
  TextColumns table({"CHUNK", "ACTIONS", "POSITION cm", "ROTATION deg", "GRIPPER"});
  for (std::size_t replan = 0; replan < by_start.size(); ++replan) {
    if (by_start[replan].count > 0) table.add(by_start[replan].row(std::to_string(replan)));
  }
  table.add(all.row("all"));
  std::cout << table.render();
  return kExitOk;
}

// Which evaluation a journal belongs to: resuming another one would mix results.
nlohmann::json journal_header(const EvalOptions& eval, const host::EvaluationRequest& request) {
  nlohmann::json shifts = nlohmann::json::array();
  for (const auto& shift : request.shifts) shifts.push_back(host::shift_name(shift));
  return {{"command", "gambench eval"},
          {"policy", eval.policy},
          {"checkpoint", std::filesystem::absolute(eval.checkpoint).lexically_normal().string()},
          {"checkpoint_record", host::file_content_key({eval.checkpoint / host::kCheckpointRecord})},
          {"tasks", request.tasks},
          {"noise_seeds", request.noise_seeds},
          {"shifts", shifts},
          {"task_overrides", request.task_overrides}};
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
  auto created = registry.create_policy(eval.policy);
  if (!created.ok()) throw host::ConfigErrors({{"--policy " + eval.policy, created.error().details}});
  auto policy = std::move(created).value();
  try {
    policy->load(eval.checkpoint.string());
  } catch (const std::exception& e) {
    throw host::ConfigErrors({{"--checkpoint " + eval.checkpoint.string(), e.what()}});
  }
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
  std::optional<host::EpisodeJournal> journal;
  std::string crash_note = "give --out FILE to keep finished episodes";
  if (!eval.out.empty()) {
    journal.emplace(host::journal_path_for(eval.out), journal_header(eval, request), eval.resume);
    if (!journal->finished().empty()) {
      std::cerr << "resuming: " << journal->finished().size() << " episode(s) already finished in "
                << journal->path().string() << "\n";
    }
    crash_note = "the finished episodes are in " + journal->path().string() +
                 "; the same command with --resume runs the rest";
  }
  std::optional<TraceWriter> trace;
  host::EvaluationStepObserver on_step;
  if (!eval.trace.empty()) {
    trace.emplace(eval.trace);
    on_step = [&](std::size_t episode, const EpisodeSpec& spec, const host::PolicyStep& step) {
      trace->write(episode, spec, step);
    };
  }
  host::EpisodeWatch watch(eval.limits, crash_note);
  host::EvaluationSafeguards safeguards;
  safeguards.watch = &watch;
  if (journal) {
    safeguards.journal = &*journal;
    safeguards.finished = journal->finished();
  }
  const auto records =
      host::evaluate_policy(registry, *policy, request, host::episode_counter_on_stderr(), on_step, safeguards);
  if (trace) trace->finish();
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
    journal->remove();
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
  command->add_flag("--resume", eval_options->resume,
                    "continue an evaluation that was interrupted: skip the episodes already in OUT.partial");
  command->add_flag("--force", eval_options->force, "replace an --out or --trace file that is not of its kind");
  add_time_limit_options(command, eval_options->limits);
  command->callback([&options, &run, eval_options] { run = [&options, eval_options] { return evaluate(options, *eval_options); }; });
}

}  // namespace gambench::cli
