// A trained policy evaluated on tasks: each task's grid x noise seeds x shifts, the
// same episode specs for every policy, so rows of a table can be paired episode by
// episode (McNemar).
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "evaluation/episode_record.hpp"
#include "evaluation/rollout.hpp"
#include "plugin_loading/plugin_registry.hpp"

namespace gambench::host {

struct EvaluationRequest {
  std::vector<std::string> tasks;
  std::vector<std::int64_t> noise_seeds;
  std::vector<Shift> shifts{Shift{}};
  std::vector<std::string> task_overrides;  // key=value for every task
  // ACT's temporal ensembling with weight exp(-m i): act() at every step (rollout.hpp).
  std::optional<double> temporal_ensemble;
};

class EpisodeJournal;
class EpisodeWatch;

// What guards an evaluation against losing work: episodes finished by an earlier run
// (not run again; matched by task, shift, noise seed and grid index), a journal every
// new episode is written to as it ends, and a watchdog over every plugin call.
struct EvaluationSafeguards {
  std::vector<EpisodeRecord> finished;
  EpisodeJournal* journal = nullptr;
  EpisodeWatch* watch = nullptr;
};

// Every episode of the request in a fixed order (task, shift, noise seed, grid index).
// The task renders frames at the policy's observed_image_size(). on_episode sees each
// finished episode with the count done so far and the total; on_step every action of
// episode number `episode` (its index in the result) before it is executed.
using EvaluationStepObserver = std::function<void(std::size_t episode, const EpisodeSpec&, const PolicyStep&)>;
std::vector<EpisodeRecord> evaluate_policy(
    const PluginRegistry& plugins, Policy& policy, const EvaluationRequest& request,
    const std::function<void(const EpisodeRecord&, std::size_t done, std::size_t total)>& on_episode = {},
    const EvaluationStepObserver& on_step = {}, const EvaluationSafeguards& safeguards = {});

// The tasks of which every episode ended in a plugin error, each with its first error:
// such a task measured nothing, and a command must not report it as a 0% result.
std::vector<std::pair<std::string, std::string>> tasks_without_a_measurement(const std::vector<EpisodeRecord>& records);

// The on_episode of a command: "evaluate N/M episodes, K successes" on stderr, in place
// on a terminal and a line per 24-episode grid in a log file (and published to a
// parent `gambench run`); an episode's error on a line of its own.
std::function<void(const EpisodeRecord&, std::size_t done, std::size_t total)> episode_counter_on_stderr();

}  // namespace gambench::host
