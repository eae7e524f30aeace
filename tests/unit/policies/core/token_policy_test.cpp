// TokenPolicy's token rows and what it does when a generated sequence does not decode.
#include "policy_core/token_policy.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../../../support/expect_throws_message.hpp"
#include "../../../support/silent_progress.hpp"
#include "../../../support/synthetic_demos.hpp"
#include "policy_core/chunk_tokenizers.hpp"

namespace gambench::policy_core {
namespace {

TEST(TokenRows, PadWithTheEndTokenAndStopAtItOnlyWhereLengthsVary) {
  EXPECT_EQ(padded_tokens({3, 1}, 4, 9), (std::vector<int64_t>{3, 1, 9, 9}));
  EXPECT_THROW(padded_tokens({1, 2, 3}, 2, 9), std::invalid_argument);
  EXPECT_EQ(unpadded_tokens({3, 1, 9, 2}, 9, /*variable_length=*/true), (std::vector<int>{3, 1}));
  EXPECT_EQ(unpadded_tokens({3, 1, 9, 2}, 9, /*variable_length=*/false), (std::vector<int>{3, 1, 9, 2}));
}

// Two tokens per chunk that never decode: every act() is an invalid decode.
class NeverDecodes : public ChunkTokenizer {
 public:
  void fit(const std::vector<Eigen::MatrixXd>&, const Config&) override {}
  int64_t vocabulary() const override { return 4; }
  bool variable_length() const override { return false; }
  std::vector<int> encode(const Eigen::MatrixXd&) const override { return {1, 2}; }
  std::optional<Eigen::MatrixXd> decode(const std::vector<int>&) const override { return std::nullopt; }
  void save(torch::serialize::OutputArchive&) const override {}
  void load(torch::serialize::InputArchive&, const Config&, Eigen::Index) override {}
};

// Never decodes, but repairs every sequence into a chunk 2 cm ahead of the anchor pose.
class RepairsTwoCentimetresAhead final : public NeverDecodes {
 public:
  std::optional<Eigen::MatrixXd> repaired(const std::vector<int>&) const override {
    Eigen::MatrixXd chunk = Eigen::MatrixXd::Zero(30, 10);  // the default horizon's waypoints
    chunk.col(0).setConstant(0.02);
    chunk.col(3).setOnes();  // the 6-D identity: columns (1, 0, 0) and (0, 1, 0)
    chunk.col(7).setOnes();
    chunk.col(9).setOnes();
    return chunk;
  }
};

Config defaults(const ConfigSchema& schema) {
  Config config;
  for (const auto& key : schema.keys()) config.set(key.name, *key.default_value, "default");
  return config;
}

// Two training steps of a small model on the synthetic demos, which it returns;
// `config` is what it trained with: the defaults and `waypoints`, if given.
Dataset trained_briefly(TokenPolicy& policy, Config& config, const std::string& waypoints = "") {
  config = defaults(policy.config_schema());
  if (!waypoints.empty()) config.set("tokens.waypoints", waypoints, "test");
  config.set("train.steps", std::int64_t{2}, "test");
  config.set("train.batch_size", std::int64_t{4}, "test");
  config.set("model.width", std::int64_t{16}, "test");
  test::SilentProgress progress;
  Dataset data = test::synthetic_demos(false);
  policy.train(data, config, progress);
  return data;
}

TEST(TokenPolicy, AnInvalidDecodeHoldsTheObservedPoseAndIsCounted) {
  TokenPolicy policy({"never_decodes", [] { return std::make_unique<NeverDecodes>(); }, [](ConfigSchema&) {}});
  Config config;
  const Dataset data = trained_briefly(policy, config);
  EXPECT_EQ(policy.invalid_decodes(), 0);
  const Observation& observation = data.demos[0].observations[2];
  const ActionChunk actions = policy.act(observation);
  ASSERT_EQ(actions.size(), static_cast<std::size_t>(config.integer("execute_steps")));
  for (const Action& action : actions) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(action.position[i], observation.proprio.end_effector.position[i], 1e-6);
    }
    EXPECT_EQ(action.gripper, 1.0);  // nothing commanded yet: open
  }
  EXPECT_EQ(policy.invalid_decodes(), 1);
}

TEST(TokenPolicy, ARepairedInvalidDecodeExecutesTheRepairAndIsCounted) {
  TokenPolicy policy({"repairs", [] { return std::make_unique<RepairsTwoCentimetresAhead>(); }, [](ConfigSchema&) {}});
  Config config;
  const Dataset data = trained_briefly(policy, config);
  const Observation& observation = data.demos[0].observations[2];
  const ActionChunk actions = policy.act(observation);
  ASSERT_EQ(actions.size(), static_cast<std::size_t>(config.integer("execute_steps")));
  for (const Action& action : actions) {
    double squared = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double offset = action.position[i] - observation.proprio.end_effector.position[i];
      squared += offset * offset;
    }
    EXPECT_NEAR(std::sqrt(squared), 0.02, 1e-5);  // anchored at the observed pose: 2 cm away, not held
  }
  EXPECT_EQ(policy.invalid_decodes(), 1);
}

// Decodes nothing, and keeps the rows of the chunks it was fitted on.
class RecordsFittedRows final : public NeverDecodes {
 public:
  explicit RecordsFittedRows(std::shared_ptr<Eigen::Index> rows) : rows_(std::move(rows)) {}
  void fit(const std::vector<Eigen::MatrixXd>& chunks, const Config&) override { *rows_ = chunks.front().rows(); }

 private:
  std::shared_ptr<Eigen::Index> rows_;
};

TEST(TokenPolicy, TokensWaypointsChoosesTheHorizonOrTheExecutedWaypoints) {
  for (const bool executed_by_default : {false, true}) {
    for (const std::string waypoints : {"", "horizon", "executed"}) {
      auto rows = std::make_shared<Eigen::Index>(0);
      TokenPolicy policy({"records", [rows] { return std::make_unique<RecordsFittedRows>(rows); },
                          [](ConfigSchema&) {}, executed_by_default});
      Config config;
      trained_briefly(policy, config, waypoints);
      const bool executed = waypoints.empty() ? executed_by_default : waypoints == "executed";
      EXPECT_EQ(config.string("tokens.waypoints"), executed ? "executed" : "horizon");
      EXPECT_EQ(*rows, config.integer(executed ? "execute_steps" : "horizon")) << waypoints;
      EXPECT_NE(config.integer("execute_steps"), config.integer("horizon"));  // the two must be told apart
    }
  }
}

TEST(TokenPolicy, BeastOnTheExecutedWaypointsNeedsNoMoreControlPointsThanWaypoints) {
  TokenPolicy policy(beast_variant());
  Config config;
  // 10 control points (the default) for the 5 executed waypoints.
  GAMBENCH_EXPECT_CONFIG_ERROR(trained_briefly(policy, config, "executed"), "beast.control_points",
                               ::testing::HasSubstr("exceeds the 5 waypoints"));
}

}  // namespace
}  // namespace gambench::policy_core
