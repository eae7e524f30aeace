#include "evaluation/rollout.hpp"

#include <cmath>
#include <exception>

#include "config/config_loader.hpp"
#include "evaluation/temporal_ensemble.hpp"

namespace gambench::host {
namespace {

bool finite(const Action& a) {
  for (double v : a.position) if (!std::isfinite(v)) return false;
  for (double v : a.rotation) if (!std::isfinite(v)) return false;
  return std::isfinite(a.gripper);
}

bool fail_on_non_finite(EpisodeOutcome& outcome, const Action& action, std::size_t chunk_step) {
  if (finite(action)) return false;
  outcome.error = "policy.act() returned a non-finite action at chunk step " + std::to_string(chunk_step);
  outcome.success = outcome.success_strict = false;
  return true;
}

// Tells the monitor (if any) that a plugin call runs for as long as it lives.
class MonitoredCall final {
 public:
  MonitoredCall(PluginCallMonitor* monitor, const char* call) : monitor_(monitor) {
    if (monitor_ != nullptr) monitor_->enter(call);
  }
  ~MonitoredCall() {
    if (monitor_ != nullptr) monitor_->leave();
  }
  MonitoredCall(const MonitoredCall&) = delete;
  MonitoredCall& operator=(const MonitoredCall&) = delete;

 private:
  PluginCallMonitor* monitor_;
};

// Runs fn, turning any exception into outcome.error with the plugin call named.
template <typename Fn>
bool guarded(EpisodeOutcome& outcome, const char* call, Fn&& fn, PluginCallMonitor* monitor = nullptr) {
  try {
    const MonitoredCall monitored(monitor, call);
    fn();
    return true;
  } catch (const std::exception& e) {
    outcome.error = std::string(call) + ": " + e.what();
  } catch (...) {
    outcome.error = std::string(call) + ": unknown exception";
  }
  outcome.success = outcome.success_strict = false;
  return false;
}

void finish(EpisodeOutcome& outcome, const StepResult& step) {
  outcome.grasped = outcome.grasped || step.grasped;
  outcome.success = step.success;
  outcome.success_strict = step.success_strict;
  outcome.failure_reason = step.failure_reason;
  outcome.stages_completed = step.stages_completed;
  outcome.stages = step.stages;
  outcome.diagnostics = step.diagnostics;
}

}  // namespace

std::shared_ptr<Task> make_task(const PluginRegistry& plugins, const std::string& name,
                                const std::vector<std::string>& overrides) {
  const PluginRecord* record = plugins.find(PluginKind::task, name);
  if (record == nullptr) throw ConfigErrors({{"--task " + name, plugins.not_found(PluginKind::task, name).details}});
  const std::string subject = "task '" + name + "'";
  const Config config = build_config(record->schema, {}, overrides, "--task " + name, subject);
  auto created = plugins.create_task(name);
  if (!created.ok()) throw std::runtime_error(created.error().message());
  auto task = std::move(created).value();
  try {
    task->configure(config);
  } catch (const ConfigError& e) {
    throw located(e, config, "--task " + name, subject);
  }
  return task;
}

EpisodeOutcome run_expert_episode(Task& task, const EpisodeSpec& spec, std::uint64_t expert_seed, Demo* record) {
  EpisodeOutcome outcome;
  outcome.spec = spec;
  Observation observation;
  std::unique_ptr<Expert> expert;
  if (!guarded(outcome, "task.reset()", [&] { observation = task.reset(spec); })) return outcome;
  if (!guarded(outcome, "task.expert()", [&] {
        expert = task.expert();
        expert->reset(spec, expert_seed);
        outcome.strategy = expert->strategy();
        outcome.speed_scale = expert->speed_scale();
      })) {
    return outcome;
  }
  bool recording = record != nullptr;
  StepResult step;
  while (!step.done) {
    Action action;
    if (!guarded(outcome, "expert.act()", [&] { action = expert->act(observation); })) return outcome;
    if (!finite(action)) {
      outcome.error = "expert.act() returned a non-finite action";
      return outcome;
    }
    if (recording) {
      record->observations.push_back(observation);
      record->actions.push_back(action);
      if (expert->finished()) recording = false;
    }
    if (!guarded(outcome, "task.step()", [&] { step = task.step(action); })) return outcome;
    observation = step.observation;
    ++outcome.steps;
    outcome.grasped = outcome.grasped || step.grasped;
  }
  finish(outcome, step);
  if (record != nullptr) {
    const TaskInfo info = task.info();
    record->task = info.name;
    record->instruction = info.instruction;
    record->control_hz = info.control_hz;
    record->spec = spec;
    record->strategy = outcome.strategy;
    record->speed_scale = outcome.speed_scale;
  }
  return outcome;
}

EpisodeOutcome run_policy_episode(Task& task, Policy& policy, const EpisodeSpec& spec,
                                  const PolicyStepObserver& on_step, PluginCallMonitor* monitor,
                                  std::optional<double> temporal_ensemble) {
  EpisodeOutcome outcome;
  outcome.spec = spec;
  Observation observation;
  if (!guarded(outcome, "task.reset()", [&] { observation = task.reset(spec); }, monitor)) return outcome;
  const TaskInfo info = task.info();
  if (!guarded(
          outcome, "policy.reset()",
          [&] { policy.reset({info.name, info.instruction, spec.seed, info.control_hz, info.max_steps}); }, monitor)) {
    return outcome;
  }
  StepResult step;
  std::optional<TemporalEnsemble> ensemble;
  if (temporal_ensemble) ensemble.emplace(*temporal_ensemble);
  for (int replan = 0; !step.done; ++replan) {
    ActionChunk chunk;
    if (!guarded(outcome, "policy.act()", [&] { chunk = policy.act(observation); }, monitor)) return outcome;
    if (chunk.empty()) {
      outcome.error = "policy.act() returned an empty chunk";
      return outcome;
    }
    if (ensemble) {
      for (std::size_t i = 0; i < chunk.size(); ++i) {
        if (fail_on_non_finite(outcome, chunk[i], i)) return outcome;  // it would taint every mean
      }
      ensemble->add(chunk);
      chunk = {ensemble->next()};  // one step, then ask again
    }
    for (std::size_t i = 0; i < chunk.size() && !step.done; ++i) {
      if (fail_on_non_finite(outcome, chunk[i], i)) return outcome;
      if (on_step) on_step({outcome.steps, replan, i, &observation, &chunk[i], outcome.steps > 0 ? &step : nullptr});
      if (!guarded(outcome, "task.step()", [&] { step = task.step(chunk[i]); }, monitor)) return outcome;
      observation = step.observation;
      ++outcome.steps;
      outcome.grasped = outcome.grasped || step.grasped;
    }
  }
  finish(outcome, step);
  return outcome;
}

std::vector<EpisodeSpec> evaluation_episodes(Task& task, const std::vector<std::int64_t>& noise_seeds) {
  std::vector<EpisodeSpec> out;
  for (std::int64_t seed : noise_seeds) {
    for (EpisodeSpec spec : task.episodes()) {
      spec.seed = static_cast<std::uint64_t>(seed);
      out.push_back(spec);
    }
  }
  return out;
}

}  // namespace gambench::host
