// The tokenizer baselines (fast, beast, bins) as the host drives them: training lowers
// the token loss, the metrics the comparison reads are there, a seed reproduces its
// actions, a checkpoint keeps them, and an episode runs to its end.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "../../support/silent_progress.hpp"
#include "policy_test_support.hpp"

namespace gambench::host {
namespace {

namespace fs = std::filesystem;

class TokenPolicyPlugin : public ::testing::TestWithParam<std::string> {
 protected:
  static void SetUpTestSuite() {
    registry_.scan({GAMBENCH_BUILD_PLUGIN_DIR});
    data_ = test::expert_demos(registry_, "stack_block", {}, 4);
    data_.demos.back().held_out = true;
  }
  std::shared_ptr<Policy> trained(const std::vector<std::string>& overrides,
                                  std::map<std::string, double>* metrics = nullptr) {
    auto policy = std::move(registry_.create_policy(GetParam())).value();
    test::SilentProgress progress;
    const TrainSummary summary = policy->train(data_, test::policy_config(registry_, GetParam(), overrides), progress);
    if (metrics != nullptr) {
      for (const auto& [name, value] : summary.metrics) (*metrics)[name] = value;
    }
    return policy;
  }
  // Small enough for a test: a narrow trunk, short chunks, few steps, and for FAST a
  // byte-pair vocabulary that 3 demos' chunks fill with frequent tokens (65 coefficient
  // symbols at horizon 10 and scale 10, then 31 merges).
  std::vector<std::string> small(std::vector<std::string> overrides) const {
    overrides.insert(overrides.end(), {"model.width=32", "train.batch_size=32", "train.threads=1", "horizon=10"});
    if (GetParam() == "fast") overrides.push_back("fast.vocabulary=96");
    if (GetParam() == "beast") overrides.push_back("beast.control_points=5");
    return overrides;
  }
  static PluginRegistry registry_;
  static Dataset data_;
};
PluginRegistry TokenPolicyPlugin::registry_;
Dataset TokenPolicyPlugin::data_;

TEST_P(TokenPolicyPlugin, TrainingLowersTheTokenLossAndReportsTheComparisonsMetrics) {
  std::map<std::string, double> few, many;
  trained(small({"train.steps=2", "train.warmup=0"}), &few);
  trained(small({"train.steps=120", "train.warmup=5"}), &many);
  EXPECT_LT(many.at("final_cls"), 0.8 * few.at("final_cls"));
  for (const char* name : {"tokens_per_chunk", "compression_ratio", "heldout_tokenizer_position_error_cm",
                           "heldout_tokenizer_rotation_error_deg", "heldout_token_accuracy", "act_latency_ms",
                           "heldout_invalid_decodes", "heldout_position_error"}) {
    EXPECT_TRUE(many.contains(name)) << name;
  }
  EXPECT_GT(many.at("tokens_per_chunk"), 0.0);
  EXPECT_LE(many.at("heldout_tokenizer_position_error_cm"), 5.0);  // the codec alone, before any learning
}

TEST_P(TokenPolicyPlugin, SameSeedGivesIdenticalActionsAndSaveLoadKeepsThem) {
  const Observation& observation = data_.demos[0].observations[3];
  auto a = trained(small({"train.steps=20", "execute_steps=4"}));
  auto b = trained(small({"train.steps=20", "execute_steps=4"}));
  const ActionChunk chunk = a->act(observation);
  EXPECT_EQ(chunk.size(), 4u);
  test::expect_same_chunk(chunk, b->act(observation));
  EXPECT_FALSE(a->embedding().empty());

  const fs::path dir = fs::temp_directory_path() / ("gambench_token_policy_" + GetParam());
  fs::remove_all(dir);
  fs::create_directories(dir);
  a->save(dir.string());
  auto loaded = std::move(registry_.create_policy(GetParam())).value();
  loaded->load(dir.string());
  test::expect_same_chunk(chunk, loaded->act(observation));
  fs::remove_all(dir);
}

TEST_P(TokenPolicyPlugin, PolicyEpisodeRunsToTheEndWithFiniteActions) {
  auto policy = trained(small({"train.steps=10"}));
  test::expect_episode_runs_to_the_end(registry_, *policy);
}

INSTANTIATE_TEST_SUITE_P(Tokenizers, TokenPolicyPlugin, ::testing::Values("fast", "beast", "bins"));

}  // namespace
}  // namespace gambench::host
