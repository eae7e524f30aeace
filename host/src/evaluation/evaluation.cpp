#include "evaluation/evaluation.hpp"

#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "evaluation/episode_journal.hpp"
#include "evaluation/episode_watch.hpp"
#include "process/progress_line.hpp"

namespace gambench::host {

std::function<void(const EpisodeRecord&, std::size_t, std::size_t)> episode_counter_on_stderr() {
  struct Counter {
    ProgressLine line = ProgressLine::on_stderr();
    std::int64_t successes = 0;
  };
  auto counter = std::make_shared<Counter>();
  return [counter](const EpisodeRecord& record, std::size_t done, std::size_t total) {
    counter->successes += record.outcome.success;
    if (!record.outcome.error.empty()) counter->line.note(record.task + ": " + record.outcome.error);
    counter->line.update("evaluate", done, total, "episodes", std::to_string(counter->successes) + " successes");
    if (done == total) counter->line.finish();
  };
}

std::vector<EpisodeRecord> evaluate_policy(
    const PluginRegistry& plugins, Policy& policy, const EvaluationRequest& request,
    const std::function<void(const EpisodeRecord&, std::size_t, std::size_t)>& on_episode,
    const EvaluationStepObserver& on_step, const EvaluationSafeguards& safeguards) {
  std::vector<std::string> overrides;
  if (policy.observed_image_size() > 0) overrides.push_back("image_size=" + std::to_string(policy.observed_image_size()));
  if (policy.observes_wrist_camera()) overrides.push_back("wrist_camera=true");
  overrides.insert(overrides.end(), request.task_overrides.begin(), request.task_overrides.end());
  std::vector<std::pair<std::shared_ptr<Task>, std::vector<EpisodeSpec>>> plan;
  std::size_t total = 0;
  for (const auto& name : request.tasks) {
    auto task = make_task(plugins, name, overrides);
    std::vector<EpisodeSpec> specs;
    for (const Shift& shift : request.shifts) {
      for (EpisodeSpec spec : evaluation_episodes(*task, request.noise_seeds)) {
        spec.shift = shift;
        specs.push_back(spec);
      }
    }
    total += specs.size();
    plan.emplace_back(std::move(task), std::move(specs));
  }
  auto identity = [](const std::string& task, const EpisodeSpec& spec) {
    return task + "/" + shift_name(spec.shift) + "/" + std::to_string(spec.seed) + "/" + std::to_string(spec.index);
  };
  std::map<std::string, const EpisodeRecord*> finished;
  for (const auto& record : safeguards.finished) finished[identity(record.task, record.outcome.spec)] = &record;
  std::vector<EpisodeRecord> records;
  for (std::size_t t = 0; t < plan.size(); ++t) {
    const std::string& task_name = request.tasks[t];
    for (const EpisodeSpec& spec : plan[t].second) {
      if (const auto done = finished.find(identity(task_name, spec)); done != finished.end()) {
        records.push_back(*done->second);
        if (on_episode) on_episode(records.back(), records.size(), total);
        continue;
      }
      PolicyStepObserver observer;
      if (on_step) observer = [&, episode = records.size()](const PolicyStep& s) { on_step(episode, spec, s); };
      if (safeguards.watch != nullptr) {
        WatchedEpisode watched;
        watched.description = "episode " + std::to_string(records.size()) + " (" + task_name + " grid " +
                              std::to_string(spec.index) + ", noise seed " + std::to_string(spec.seed) + ", shift " +
                              shift_name(spec.shift) + ")";
        if (safeguards.journal != nullptr) {
          safeguards.journal->prepare_crash_line(watched, spec, task_name);
          watched.on_timeout = [&, task_name](const std::string& reason) {
            EpisodeRecord timed_out{task_name, {}};
            timed_out.outcome.spec = spec;
            timed_out.outcome.error = reason;
            safeguards.journal->append(timed_out);
          };
        }
        safeguards.watch->begin(std::move(watched));
      }
      records.push_back({task_name, run_policy_episode(*plan[t].first, policy, spec, observer, safeguards.watch,
                                                             request.temporal_ensemble)});
      if (safeguards.watch != nullptr) safeguards.watch->end();
      if (safeguards.journal != nullptr) safeguards.journal->append(records.back());
      if (on_episode) on_episode(records.back(), records.size(), total);
    }
  }
  return records;
}

std::vector<std::pair<std::string, std::string>> tasks_without_a_measurement(const std::vector<EpisodeRecord>& records) {
  std::vector<std::string> order;
  std::map<std::string, std::pair<std::size_t, std::string>> failed;  // task -> (episodes without error, first error)
  for (const auto& record : records) {
    auto [entry, inserted] = failed.try_emplace(record.task, 0, "");
    if (inserted) order.push_back(record.task);
    if (record.outcome.error.empty()) {
      ++entry->second.first;
    } else if (entry->second.second.empty()) {
      entry->second.second = record.outcome.error;
    }
  }
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& task : order) {
    if (failed[task].first == 0) out.emplace_back(task, failed[task].second);
  }
  return out;
}

}  // namespace gambench::host
