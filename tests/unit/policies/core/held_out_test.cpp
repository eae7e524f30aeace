#include <gtest/gtest.h>

#include <cmath>

#include "policy_core/held_out.hpp"

namespace gambench::policy_core {
namespace {

Demo demo_of(const std::string& task, std::uint64_t seed, std::size_t steps, const Action& action) {
  Demo demo;
  demo.task = task;
  demo.spec.seed = seed;
  demo.observations.resize(steps);
  demo.actions.assign(steps, action);
  return demo;
}

std::vector<std::uint64_t> seeds_of(const Dataset& data, const std::string& task) {
  std::vector<std::uint64_t> seeds;
  for (const auto& d : data.demos) {
    if (d.task == task) seeds.push_back(d.spec.seed);
  }
  return seeds;
}

TEST(HeldOutSplit, SeparatesTheMarkedDemosAndKeepsFileOrder) {
  Dataset data;
  data.key = "k";
  for (std::uint64_t i = 0; i < 6; ++i) {
    data.demos.push_back(demo_of(i % 2 == 0 ? "a" : "b", i, 1, {}));
    data.demos.back().held_out = i >= 4;
  }
  const DemoSplit split = split_held_out(data);
  EXPECT_EQ(seeds_of(split.train, "a"), (std::vector<std::uint64_t>{0, 2}));
  EXPECT_EQ(seeds_of(split.train, "b"), (std::vector<std::uint64_t>{1, 3}));
  EXPECT_EQ(seeds_of(split.held_out, "a"), (std::vector<std::uint64_t>{4}));
  EXPECT_EQ(seeds_of(split.held_out, "b"), (std::vector<std::uint64_t>{5}));
  EXPECT_EQ(split.train.key, "k");
  EXPECT_NE(split.held_out.key, "k");
}

TEST(HeldOutSplit, AFileWithoutMarksTrainsOnEveryDemo) {
  Dataset data;
  for (std::uint64_t i = 0; i < 3; ++i) data.demos.push_back(demo_of("a", i, 1, {}));
  const DemoSplit split = split_held_out(data);
  EXPECT_EQ(split.train.demos.size(), 3u);
  EXPECT_TRUE(split.held_out.demos.empty());
}

TEST(HeldOutSplit, RefusesToHoldOutEveryDemo) {
  Dataset data;
  for (std::uint64_t i = 0; i < 2; ++i) {
    data.demos.push_back(demo_of("a", i, 1, {}));
    data.demos.back().held_out = true;
  }
  EXPECT_THROW(split_held_out(data), std::invalid_argument);
}

// Sends the same chunk whatever it sees, and counts its calls.
class ConstantPolicy final : public Policy {
 public:
  explicit ConstantPolicy(Action action) : action_(action) {}
  ConfigSchema config_schema() const override { return {}; }
  TrainSummary train(const Dataset&, const Config&, Progress&) override { return {}; }
  void save(const std::string&) const override {}
  void load(const std::string&) override {}
  void reset(const EpisodeInfo&) override { ++resets; }
  ActionChunk act(const Observation&) override {
    ++calls;
    return ActionChunk(3, action_);
  }
  std::vector<float> embedding() const override { return {}; }
  int resets = 0, calls = 0;

 private:
  Action action_;
};

TEST(HeldOutActionError, MeasuresTheExecutedActionsAgainstTheDemosOwn) {
  Dataset held_out;
  held_out.demos.push_back(demo_of("a", 0, 7, Action{{0.1, 0.2, 0.3}, {0.0, 0.0, 0.0}, 1.0}));
  held_out.demos.push_back(demo_of("a", 1, 5, Action{{0.1, 0.2, 0.3}, {0.0, 0.0, 0.0}, 1.0}));
  Demo delta = demo_of("a", 2, 5, Action{});
  delta.convention = ActionConvention::delta;  // no absolute targets to compare with
  held_out.demos.push_back(delta);
  ConstantPolicy policy(Action{{0.13, 0.24, 0.3}, {0.0, 0.0, 0.2}, -0.5});
  const HeldOutActionError error = held_out_action_error(policy, held_out);
  EXPECT_EQ(error.actions, 12u);
  EXPECT_EQ(policy.resets, 2);
  EXPECT_EQ(policy.calls, 3 + 2);  // a chunk starts at steps 0, 3, 6 and at 0, 3
  EXPECT_NEAR(error.position_m, 0.05, 1e-9);
  EXPECT_NEAR(error.rotation_rad, 0.2, 1e-9);
  EXPECT_DOUBLE_EQ(error.gripper_agreement, 0.0);
}

TEST(HeldOutActionError, AReplayOfTheDemoHasNoError) {
  Dataset held_out;
  held_out.demos.push_back(demo_of("a", 0, 4, Action{{0.1, 0.2, 0.3}, {3.0, 0.0, 0.0}, -1.0}));
  ConstantPolicy policy(Action{{0.1, 0.2, 0.3}, {3.0, 0.0, 0.0}, -0.2});
  const HeldOutActionError error = held_out_action_error(policy, held_out);
  EXPECT_EQ(error.actions, 4u);
  EXPECT_NEAR(error.position_m, 0.0, 1e-12);
  EXPECT_NEAR(error.rotation_rad, 0.0, 1e-7);
  EXPECT_DOUBLE_EQ(error.gripper_agreement, 1.0);
}

}  // namespace
}  // namespace gambench::policy_core
