// The four task plugins as the host loads them: their grids, their experts.
#include <gtest/gtest.h>
#include <algorithm>
#include <map>
#include <set>

#include "core/rollout.hpp"

namespace gambench::host {
namespace {

const std::vector<std::string> kTasks = {"put_spoon", "put_carrot", "stack_block", "put_eggplant"};

class TaskPlugins : public ::testing::TestWithParam<std::string> {
 protected:
  static void SetUpTestSuite() { registry_.scan({GAMBENCH_BUILD_PLUGIN_DIR}); }
  static PluginRegistry registry_;
};
PluginRegistry TaskPlugins::registry_;

TEST_P(TaskPlugins, GridHas24DistinctDeterministicEpisodes) {
  auto task = make_task(registry_, GetParam(), {});
  const auto grid = task->episodes();
  ASSERT_EQ(grid.size(), 24u);
  std::set<std::vector<double>> distinct;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    EXPECT_EQ(grid[i].index, i);
    EXPECT_EQ(grid[i].task, GetParam());
    std::vector<double> values;
    for (const auto& p : grid[i].parameters) values.push_back(p.value);
    distinct.insert(values);
  }
  EXPECT_EQ(distinct.size(), 24u);
  const auto again = make_task(registry_, GetParam(), {})->episodes();
  for (std::size_t i = 0; i < grid.size(); ++i) {
    for (std::size_t p = 0; p < grid[i].parameters.size(); ++p) {
      EXPECT_EQ(grid[i].parameters[p].value, again[i].parameters[p].value);
    }
  }
}

TEST_P(TaskPlugins, InfoHasTheInstructionAndStepLimit) {
  auto task = make_task(registry_, GetParam(), {});
  const TaskInfo info = task->info();
  EXPECT_EQ(info.name, GetParam());
  EXPECT_FALSE(info.instruction.empty());
  EXPECT_EQ(info.max_steps, GetParam() == "put_eggplant" ? 120 : 60);
  EXPECT_DOUBLE_EQ(info.control_hz, 5.0);
}

TEST_P(TaskPlugins, ExpertSolvesSampleGridEpisodes) {
  auto task = make_task(registry_, GetParam(), {});
  const auto grid = task->episodes();
  for (std::size_t i : {std::size_t{0}, std::size_t{9}, std::size_t{17}}) {
    const EpisodeOutcome outcome = run_expert_episode(*task, grid[i], 100 + i, nullptr);
    EXPECT_TRUE(outcome.error.empty()) << outcome.error;
    EXPECT_TRUE(outcome.success) << GetParam() << " grid " << i << ": " << outcome.failure_reason;
    EXPECT_TRUE(outcome.grasped);
  }
}

TEST_P(TaskPlugins, ExpertVariesStrategyAndSpeedWithItsSeed) {
  auto task = make_task(registry_, GetParam(), {});
  std::set<std::string> strategies;
  std::set<double> speeds;
  for (std::uint64_t seed = 0; seed < 12; ++seed) {
    task->reset(task->episodes()[0]);
    auto expert = task->expert();
    expert->reset(task->episodes()[0], seed);
    strategies.insert(expert->strategy());
    speeds.insert(expert->speed_scale());
  }
  EXPECT_GE(strategies.size(), 2u);
  EXPECT_GE(speeds.size(), 10u);
}

// Demonstrations are drawn by random_episode(); a grid position on the edge of (or
// outside) their spread is extrapolation for every policy. stack_block's wide square
// lay 2 cm outside it in x, and the spoon's and carrot's corners 5 mm inside.
TEST_P(TaskPlugins, RandomEpisodesSurroundEveryGridPosition) {
  auto task = make_task(registry_, GetParam(), {});
  const double inset = 0.01;
  std::map<std::string, std::pair<double, double>> spread;  // parameter -> min, max over random episodes
  for (std::uint64_t seed = 0; seed < 2000; ++seed) {
    for (const auto& p : task->random_episode(seed).parameters) {
      auto& range = spread.try_emplace(p.name, p.value, p.value).first->second;
      range = {std::min(range.first, p.value), std::max(range.second, p.value)};
    }
  }
  for (const auto& spec : task->episodes()) {
    for (const auto& p : spec.parameters) {
      if (p.name.find("yaw") != std::string::npos) continue;  // yaws are drawn around the grid's own
      const auto [low, high] = spread.at(p.name);
      if (low == high) {  // a fixed position (the eggplant's basket)
        EXPECT_EQ(p.value, low) << GetParam() << " grid " << spec.index << " " << p.name;
        continue;
      }
      EXPECT_GE(p.value - low, inset) << GetParam() << " grid " << spec.index << " " << p.name << " = " << p.value
                                      << ", random episodes from " << low;
      EXPECT_GE(high - p.value, inset) << GetParam() << " grid " << spec.index << " " << p.name << " = "
                                       << p.value << ", random episodes up to " << high;
    }
  }
}

TEST_P(TaskPlugins, RgbObservationsWhenConfigured) {
  auto task = make_task(registry_, GetParam(), {"image_size=32"});
  const Observation observation = task->reset(task->episodes()[0]);
  EXPECT_EQ(observation.rgb.width, 32);
  EXPECT_EQ(observation.rgb.rgb.size(), 32u * 32u * 3u);
  EXPECT_EQ(observation.objects.size(), 2u);
}

TEST_P(TaskPlugins, VisualAndCameraShiftsChangeTheImageAndNoShiftIsDeterministic) {
  auto task = make_task(registry_, GetParam(), {"image_size=48"});
  EpisodeSpec spec = task->episodes()[4];
  spec.seed = 2;
  const auto plain = task->reset(spec).rgb.rgb;
  EXPECT_EQ(task->reset(spec).rgb.rgb, plain);
  auto differing = [&](ShiftKind kind) {
    EpisodeSpec shifted = spec;
    shifted.shift = {kind, 1.0};
    const auto image = task->reset(shifted).rgb.rgb;
    std::size_t count = 0;
    for (std::size_t i = 0; i < image.size(); ++i) count += image[i] != plain[i];
    return static_cast<double>(count) / static_cast<double>(image.size());
  };
  EXPECT_GT(differing(ShiftKind::visual), 0.3);
  EXPECT_GT(differing(ShiftKind::camera), 0.05);
  EXPECT_EQ(differing(ShiftKind::dynamics), 0.0);  // same scene to the eye
}

INSTANTIATE_TEST_SUITE_P(AllTasks, TaskPlugins, ::testing::ValuesIn(kTasks));

TEST(TaskConfig, BadOverrideNamesTheTaskAndKey) {
  PluginRegistry registry;
  registry.scan({GAMBENCH_BUILD_PLUGIN_DIR});
  try {
    make_task(registry, "put_spoon", {"control_hz=3"});
    FAIL() << "expected ConfigErrors";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("--task put_spoon: task 'put_spoon': physics_hz (500.000000) must be a "
                                         "multiple of control_hz (3.000000)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace gambench::host
