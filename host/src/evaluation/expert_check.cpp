#include "evaluation/expert_check.hpp"

#include <chrono>

#include "evaluation/episode_record.hpp"

namespace gambench::host {

std::vector<std::string> resolve_task_names(const PluginRegistry& plugins, const std::vector<std::string>& asked) {
  std::vector<std::string> tasks;
  for (const auto& name : asked) {
    if (name != "all") {
      tasks.push_back(name);
      continue;
    }
    for (const auto& record : plugins.plugins()) {
      if (record.kind == PluginKind::task) tasks.push_back(record.name);
    }
  }
  return tasks;
}

ExpertCheck check_expert(const PluginRegistry& plugins, const std::string& name, int noise_seeds,
                         const std::vector<std::string>& overrides, ProgressLine& progress) {
  auto task = make_task(plugins, name, overrides);
  std::vector<std::int64_t> seeds;
  for (int s = 0; s < noise_seeds; ++s) seeds.push_back(s);
  const auto specs = evaluation_episodes(*task, seeds);
  ExpertCheck check{name, {}, 0, nlohmann::json::array()};
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const std::uint64_t expert_seed = kFirstExpertSeed + i;
    const auto outcome = run_expert_episode(*task, specs[i], expert_seed, nullptr);
    nlohmann::json record = to_json(EpisodeRecord{name, outcome});
    record["expert_seed"] = expert_seed;
    record["strategy"] = outcome.strategy;
    record["speed_scale"] = outcome.speed_scale;
    check.episodes.push_back(std::move(record));
    check.tally.add(outcome);
    if (!outcome.error.empty()) {
      progress.note(name + " episode " + std::to_string(i) + ": " + outcome.error);
    } else if (!outcome.success) {
      progress.note(name + " --episode " + std::to_string(specs[i].index) + " --seed " + std::to_string(specs[i].seed) +
                    " --expert-seed " + std::to_string(expert_seed) + " (" + outcome.strategy +
                    "): " + outcome.failure_reason);
    }
    progress.update("expert " + name, i + 1, specs.size(), "episodes");
  }
  progress.finish();
  check.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return check;
}

}  // namespace gambench::host
