// The regression policy plugin as the host drives it: training, checkpoints, determinism.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../../support/silent_progress.hpp"
#include "policy_test_support.hpp"
#include "../../support/expect_throws_message.hpp"

namespace gambench::host {
namespace {

using ::testing::HasSubstr;

namespace fs = std::filesystem;

class RegressionPolicy : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    registry_.scan({GAMBENCH_BUILD_PLUGIN_DIR});
    data_ = test::expert_demos(registry_, "stack_block", {}, 3);
  }
  Config config(const std::vector<std::string>& overrides) { return test::policy_config(registry_, "regression", overrides); }
  std::shared_ptr<Policy> trained(const std::vector<std::string>& overrides, double* mse = nullptr) {
    auto policy = std::move(registry_.create_policy("regression")).value();
    test::SilentProgress progress;
    const TrainSummary summary = policy->train(data_, config(overrides), progress);
    if (mse != nullptr) *mse = summary.metrics.at(0).value;
    return policy;
  }
  // What load() says of a trained checkpoint once `from` in its manifest reads `to`;
  // `dir` is where the checkpoint was.
  std::string load_error_after_editing_manifest(const std::string& name, const std::string& from,
                                                const std::string& to, std::string& dir) {
    const fs::path path = fs::temp_directory_path() / name;
    dir = path.string();
    fs::remove_all(path);
    fs::create_directories(path);
    trained({"train.steps=5"})->save(dir);
    std::string text;
    {
      std::ifstream in(path / "manifest.json");
      text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    text.replace(text.find(from), from.size(), to);
    std::ofstream(path / "manifest.json") << text;
    auto policy = std::move(registry_.create_policy("regression")).value();
    std::string error = "no error";
    try {
      policy->load(dir);
    } catch (const std::exception& e) {
      error = e.what();
    }
    fs::remove_all(path);
    return error;
  }
  static PluginRegistry registry_;
  static Dataset data_;
};
PluginRegistry RegressionPolicy::registry_;
Dataset RegressionPolicy::data_;

TEST_F(RegressionPolicy, TrainingLowersTheLoss) {
  double few = 0, many = 0;
  trained({"train.steps=2", "train.warmup=0"}, &few);
  trained({"train.steps=150", "train.warmup=10", "train.learning_rate=0.001"}, &many);
  EXPECT_LT(many, 0.5 * few);
}

TEST_F(RegressionPolicy, SameSeedGivesIdenticalActionsAndSaveLoadKeepsThem) {
  const Observation& observation = data_.demos[0].observations[3];
  auto a = trained({"train.steps=60", "execute_steps=4"});
  auto b = trained({"train.steps=60", "execute_steps=4"});
  const ActionChunk chunk = a->act(observation);
  EXPECT_EQ(chunk.size(), 4u);
  test::expect_same_chunk(chunk, b->act(observation));
  EXPECT_FALSE(a->embedding().empty());

  const fs::path dir = fs::temp_directory_path() / "gambench_regression_ckpt";
  fs::remove_all(dir);
  fs::create_directories(dir);
  a->save(dir.string());
  auto loaded = std::move(registry_.create_policy("regression")).value();
  loaded->load(dir.string());
  test::expect_same_chunk(chunk, loaded->act(observation));
  fs::remove_all(dir);
}

TEST_F(RegressionPolicy, LoadedCheckpointRefusesAnotherControlRate) {
  const fs::path dir = fs::temp_directory_path() / "gambench_regression_rate";
  fs::remove_all(dir);
  trained({"train.steps=5"})->save(dir.string());
  auto loaded = std::move(registry_.create_policy("regression")).value();
  loaded->load(dir.string());
  fs::remove_all(dir);
  const double rate = data_.demos[0].control_hz;
  EXPECT_NO_THROW(loaded->reset({"stack_block", "", 0, rate, 60}));
  GAMBENCH_EXPECT_THROWS_MESSAGE(loaded->reset({"stack_block", "", 0, rate / 2, 60}), std::invalid_argument,
                                 ::testing::AllOf(HasSubstr("regression was trained on demonstrations at "),
                                                  HasSubstr("(set the task's control_hz, or retrain)")));
}

// A top-down grasp at yaw near pi has two rotation vectors, about (0, +pi, 0) and
// (0, -pi, 0); their mean points the gripper up. The demos here alternate between
// them step by step, so a policy that averaged rotation vectors would tilt by ~180
// degrees, while the 6-D form sees one rotation.
TEST_F(RegressionPolicy, TopDownYawNearPiIsNotAveragedIntoATilt) {
  Dataset flipping = data_;
  for (auto& demo : flipping.demos) {
    for (std::size_t i = 0; i < demo.actions.size(); ++i) {
      const double yaw = i % 2 == 0 ? M_PI - 0.05 : -M_PI + 0.05;
      demo.actions[i].rotation = {M_PI * std::cos(yaw / 2), M_PI * std::sin(yaw / 2), 0.0};
    }
  }
  auto policy = std::move(registry_.create_policy("regression")).value();
  test::SilentProgress progress;
  policy->train(flipping, config({"train.steps=150", "train.warmup=10"}), progress);
  for (const Action& action : policy->act(flipping.demos[0].observations[5])) {
    const double angle = std::hypot(action.rotation[0], action.rotation[1], action.rotation[2]);
    ASSERT_GT(angle, 1e-6);
    const double kz = action.rotation[2] / angle, c = std::cos(angle);
    const double z = c + kz * kz * (1 - c);  // R(2, 2): the tool z axis' world z
    EXPECT_LT(std::acos(std::clamp(-z, -1.0, 1.0)) * 180 / M_PI, 15.0) << "tool axis tilted from straight down";
  }
}

TEST_F(RegressionPolicy, CheckpointOfOlderRotationVectorFormIsRefused) {
  std::string dir;
  const std::string error = load_error_after_editing_manifest("gambench_regression_rotvec", "\"waypoint_dims\"",
                                                               "\"waypoint_dimz\"", dir);
  EXPECT_THAT(error, HasSubstr(dir + " regresses rotation vectors")) << error;
}

TEST_F(RegressionPolicy, CheckpointOfAnotherVariantIsRefusedNamingBoth) {
  std::string dir;
  const std::string error =
      load_error_after_editing_manifest("gambench_regression_foreign", "\"regression\"", "\"gam_no_saf\"", dir);
  EXPECT_EQ(error, dir + ": checkpoint of policy 'gam_no_saf', cannot be loaded by 'regression'");
}

TEST_F(RegressionPolicy, RgbModeWithoutFramesInTheDemosIsAConfigError) {
  auto policy = std::move(registry_.create_policy("regression")).value();
  test::SilentProgress progress;
  GAMBENCH_EXPECT_CONFIG_ERROR(policy->train(data_, config({"observation=rgb"}), progress), "observation",
                               ::testing::_);
}

TEST_F(RegressionPolicy, PolicyEpisodeRunsToTheEndWithFiniteActions) {
  test::expect_episode_runs_to_the_end(registry_, *trained({"train.steps=30"}));
}

}  // namespace
}  // namespace gambench::host
