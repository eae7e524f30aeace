// What the policy plugins' tests share: a demo set from a task's scripted expert, a
// policy's config from its schema and overrides, equality of two action chunks, and a
// closed-loop episode that must run to its end.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "config/config_loader.hpp"
#include "evaluation/rollout.hpp"
#include "plugin_loading/plugin_registry.hpp"

namespace gambench::test {

// `count` expert demos of `task`, at episode seeds 0, 1, ...
inline Dataset expert_demos(const host::PluginRegistry& registry, const std::string& task_name,
                            const std::vector<std::string>& task_overrides, std::uint64_t count) {
  auto task = host::make_task(registry, task_name, task_overrides);
  Dataset data;
  for (std::uint64_t seed = 0; seed < count; ++seed) {
    Demo demo;
    host::run_expert_episode(*task, task->random_episode(seed), seed, &demo);
    data.demos.push_back(demo);
  }
  data.key = "test";
  return data;
}

// The policy's defaults with `overrides` applied; a bad override throws its diagnostics.
inline Config policy_config(const host::PluginRegistry& registry, const std::string& policy,
                            const std::vector<std::string>& overrides) {
  std::vector<host::ConfigDiagnostic> diagnostics;
  const host::PluginRecord* record = registry.find(PluginKind::policy, policy);
  Config config = host::defaults_of(record->schema, "test", policy, diagnostics);
  for (const auto& o : overrides) host::apply_override(config, record->schema, o, policy, diagnostics);
  host::throw_if_any(diagnostics);
  return config;
}

inline void expect_same_chunk(const ActionChunk& a, const ActionChunk& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].position, b[i].position) << "waypoint " << i;
    EXPECT_EQ(a[i].rotation, b[i].rotation) << "waypoint " << i;
    EXPECT_EQ(a[i].gripper, b[i].gripper) << "waypoint " << i;
  }
}

// The policy drives stack_block's first grid configuration for all of its 60 steps:
// the rollout ends an episode early, with an error, on a non-finite or malformed action.
inline void expect_episode_runs_to_the_end(const host::PluginRegistry& registry, Policy& policy) {
  auto task = host::make_task(registry, "stack_block", {});
  const host::EpisodeOutcome outcome = host::run_policy_episode(*task, policy, task->episodes()[0]);
  EXPECT_TRUE(outcome.error.empty()) << outcome.error;
  EXPECT_EQ(outcome.steps, 60);
}

}  // namespace gambench::test
