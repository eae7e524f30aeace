// The four task plugins as the host loads them: their grids, their experts.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "evaluation/rollout.hpp"
#include "../../support/expect_throws_message.hpp"

namespace gambench::host {
namespace {

using ::testing::HasSubstr;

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

// What tells one expert strategy from another, read off its actions: the grasp's wrist
// rotation, the farthest the approach swings sideways of the straight line from the
// start to the grasp (signed, + left), and the carrying height after the close.
struct StrategyTrace {
  Vec3 grasp_rotation{};
  double approach_swing = 0, carry_height = 0;
};

StrategyTrace trace_of(const Demo& demo) {
  StrategyTrace trace;
  const auto& start = demo.observations.at(0).proprio.end_effector.position;
  std::size_t close = 0;
  while (close < demo.actions.size() && demo.actions[close].gripper > 0) ++close;
  if (close == demo.actions.size()) throw std::runtime_error("the expert never closed the gripper");
  trace.grasp_rotation = demo.actions[close].rotation;
  const auto& grasp = demo.actions[close].position;
  const double dx = grasp[0] - start[0], dy = grasp[1] - start[1], length = std::hypot(dx, dy);
  for (std::size_t i = 0; i < close; ++i) {
    const double side = (-(demo.actions[i].position[0] - start[0]) * dy + (demo.actions[i].position[1] - start[1]) * dx) / length;
    if (std::abs(side) > std::abs(trace.approach_swing)) trace.approach_swing = side;
  }
  for (std::size_t i = close; i < demo.actions.size(); ++i) {
    trace.carry_height = std::max(trace.carry_height, demo.actions[i].position[2]);
  }
  return trace;
}

// A parallel-jaw gripper turned by pi (a cube's faces turned by pi/2) is the same
// grasp: strategies must differ in the path, and all grasp at one wrist rotation.
TEST_P(TaskPlugins, StrategiesDifferInPathNotInASymmetricWristTurn) {
  auto task = make_task(registry_, GetParam(), {});
  for (std::size_t episode : {std::size_t{0}, std::size_t{13}}) {
    const EpisodeSpec spec = task->episodes()[episode];
    std::map<std::string, StrategyTrace> traces;
    for (std::uint64_t seed = 0; seed < 40 && traces.size() < 4; ++seed) {
      Demo demo;
      run_expert_episode(*task, spec, seed, &demo);
      traces.emplace(demo.strategy, trace_of(demo));
    }
    ASSERT_GE(traces.size(), 2u) << GetParam();
    const StrategyTrace& first = traces.begin()->second;
    for (const auto& [name, trace] : traces) {
      for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_NEAR(trace.grasp_rotation[k], first.grasp_rotation[k], 1e-6)
            << GetParam() << " episode " << episode << ": " << name << " grasps at another wrist rotation";
      }
      for (const auto& [other_name, other] : traces) {
        if (other_name <= name) continue;
        const bool other_side = std::abs(trace.approach_swing - other.approach_swing) > 0.04;
        const bool other_height = std::abs(trace.carry_height - other.carry_height) > 0.03;
        EXPECT_TRUE(other_side || other_height)
            << GetParam() << " episode " << episode << ": " << name << " and " << other_name
            << " take the same path (swing " << trace.approach_swing << " and " << other.approach_swing
            << " m, carry height " << trace.carry_height << " and " << other.carry_height << " m)";
      }
    }
  }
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

TEST_P(TaskPlugins, WristCameraFramesAreDeterministicAndMoveWithTheGripper) {
  auto task = make_task(registry_, GetParam(), {"image_size=32", "wrist_camera=true"});
  EXPECT_TRUE(task->info().observation.wrist_rgb);
  const EpisodeSpec spec = task->episodes()[0];
  const Observation first = task->reset(spec);
  ASSERT_EQ(first.wrist_rgb.width, 32);
  ASSERT_EQ(first.wrist_rgb.rgb.size(), 32u * 32u * 3u);
  EXPECT_NE(first.wrist_rgb.rgb, first.rgb.rgb);  // another viewpoint than the scene camera's
  EXPECT_EQ(task->reset(spec).wrist_rgb.rgb, first.wrist_rgb.rgb);
  Action move;
  move.position = first.proprio.end_effector.position;
  move.position[1] += 0.05;  // the view slides over the table and its objects
  move.position[2] -= 0.04;
  move.rotation = first.proprio.end_effector.rotation;
  Observation moved;
  for (int i = 0; i < 3; ++i) moved = task->step(move).observation;
  std::size_t changed = 0;
  for (std::size_t i = 0; i < moved.wrist_rgb.rgb.size(); ++i) changed += moved.wrist_rgb.rgb[i] != first.wrist_rgb.rgb[i];
  EXPECT_GT(static_cast<double>(changed) / static_cast<double>(moved.wrist_rgb.rgb.size()), 0.02) << GetParam();
  EXPECT_TRUE(make_task(registry_, GetParam(), {"image_size=32"})->reset(spec).wrist_rgb.empty());
}

INSTANTIATE_TEST_SUITE_P(AllTasks, TaskPlugins, ::testing::ValuesIn(kTasks));

TEST(TaskConfig, AWristCameraWithoutFramesIsRefusedNamingTheKey) {
  PluginRegistry registry;
  registry.scan({GAMBENCH_BUILD_PLUGIN_DIR});
  GAMBENCH_EXPECT_THROWS_MESSAGE(make_task(registry, "put_carrot", {"wrist_camera=true"}), std::exception,
                                 HasSubstr("wrist_camera=true renders at image_size, which is 0 (state only); set "
                                           "image_size > 0 or wrist_camera=false"));
}

TEST(TaskConfig, BadOverrideNamesTheTaskAndKey) {
  PluginRegistry registry;
  registry.scan({GAMBENCH_BUILD_PLUGIN_DIR});
  GAMBENCH_EXPECT_THROWS_MESSAGE(make_task(registry, "put_spoon", {"control_hz=3"}), std::exception,
                                 HasSubstr("--task put_spoon: task 'put_spoon': physics_hz (500.000000) must be a "
                                           "multiple of control_hz (3.000000)"));
}

}  // namespace
}  // namespace gambench::host
