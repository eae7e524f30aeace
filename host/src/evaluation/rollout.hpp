// Episodes as the host runs them: task.reset -> (expert or policy) -> task.step until
// the task says done. Every plugin call is guarded: an exception or a non-finite action
// fails that episode with the message recorded, never the whole run.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <gambench/config.hpp>
#include <gambench/dataset.hpp>
#include <gambench/policy.hpp>
#include <gambench/task.hpp>

#include "plugin_loading/plugin_registry.hpp"

namespace gambench::host {

struct EpisodeOutcome {
  EpisodeSpec spec;
  bool grasped = false;
  bool success = false;         // at the final step
  bool success_strict = false;  // at the final step
  int steps = 0;
  int stages_completed = 0;    // of the goal's ordered stages, at the final step
  int stages = 1;
  std::string failure_reason;  // the task's reason at the final step
  std::string error;           // a plugin failure, if any (then success is false)
  std::string strategy;        // expert episodes
  double speed_scale = 1.0;
  std::vector<NamedValue> diagnostics;  // the task's, at the final step
};

// Episodes counted by outcome: what every table of rates is made of.
struct OutcomeTally {
  std::int64_t n = 0, success = 0, grasp = 0, strict = 0, errors = 0;

  void add(bool succeeded, bool grasped, bool succeeded_strict, bool failed_with_error = false) {
    ++n;
    success += succeeded;
    grasp += grasped;
    strict += succeeded_strict;
    errors += failed_with_error;
  }
  void add(const EpisodeOutcome& outcome) {
    add(outcome.success, outcome.grasped, outcome.success_strict, !outcome.error.empty());
  }
  OutcomeTally& operator+=(const OutcomeTally& other) {
    n += other.n;
    success += other.success;
    grasp += other.grasp;
    strict += other.strict;
    errors += other.errors;
    return *this;
  }
};

// A task plugin instance configured from its schema's defaults plus key=value overrides.
std::shared_ptr<Task> make_task(const PluginRegistry& plugins, const std::string& name,
                                const std::vector<std::string>& overrides);

// The task's expert on one episode, to the task's last step. With `record`, the
// observation/action pairs until the expert reports finished are stored in it.
EpisodeOutcome run_expert_episode(Task& task, const EpisodeSpec& spec, std::uint64_t expert_seed, Demo* record);

// One executed policy action and the observation it was chosen from, for traces.
struct PolicyStep {
  int step = 0;              // the episode's step count before this action
  int replan = 0;            // which act() call returned the chunk (0 first)
  std::size_t chunk_index = 0;  // the action's position in that chunk
  const Observation* observation = nullptr;  // the latest: what act() saw at chunk_index 0
  const Action* action = nullptr;
  // The task's evaluation of that observation (phase, stages, diagnostics): the
  // previous action's step result, so none before an episode's first action.
  const StepResult* state = nullptr;
};
using PolicyStepObserver = std::function<void(const PolicyStep&)>;

// Told of every plugin call of an episode as it starts and ends, so a watchdog can
// time it and a crash report can name it. `call` is a string literal.
class PluginCallMonitor {
 public:
  virtual ~PluginCallMonitor() = default;
  virtual void enter(const char* call) = 0;
  virtual void leave() = 0;
};

// A trained policy on one episode: every action of each returned chunk is executed
// (the policy returns as many as it wants executed before it replans). With
// `temporal_ensemble` (m), act() is called at every step instead and the overlapping
// chunks' actions are averaged (temporal_ensemble.hpp). on_step sees every action just
// before the task executes it.
EpisodeOutcome run_policy_episode(Task& task, Policy& policy, const EpisodeSpec& spec,
                                  const PolicyStepObserver& on_step = {}, PluginCallMonitor* monitor = nullptr,
                                  std::optional<double> temporal_ensemble = std::nullopt);

// The task's grid repeated once per noise seed.
std::vector<EpisodeSpec> evaluation_episodes(Task& task, const std::vector<std::int64_t>& noise_seeds);

}  // namespace gambench::host
