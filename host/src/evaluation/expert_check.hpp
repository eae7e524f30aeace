// The scripted expert measured on a task's evaluation grid x noise seeds: a task's
// demonstrations are trusted only where its expert succeeds in at least 95% of them.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "evaluation/rollout.hpp"
#include "plugin_loading/plugin_registry.hpp"
#include "process/progress_line.hpp"

namespace gambench::host {

inline constexpr std::int64_t kTrustedExpertPercent = 95;
// Episode i of a check runs the expert with seed kFirstExpertSeed + i.
inline constexpr std::uint64_t kFirstExpertSeed = 1000;

struct ExpertCheck {
  std::string task;
  OutcomeTally tally;
  double wall_seconds = 0;
  nlohmann::json episodes = nlohmann::json::array();  // each outcome, its expert seed, strategy and speed

  bool trusted() const { return tally.success * 100 >= kTrustedExpertPercent * tally.n; }
};

// The task names `asked` gives, "all" standing for every loaded task.
std::vector<std::string> resolve_task_names(const PluginRegistry& plugins, const std::vector<std::string>& asked);

// Every episode of the task's grid at noise seeds 0..noise_seeds-1; a failed or broken
// episode is noted on `progress` with the command that replays it.
ExpertCheck check_expert(const PluginRegistry& plugins, const std::string& task, int noise_seeds,
                         const std::vector<std::string>& overrides, ProgressLine& progress);

}  // namespace gambench::host
