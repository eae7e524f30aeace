// The workflows the CLI's collect and expert commands run, called as library functions
// on the fixture task.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "evaluation/demo_collection.hpp"
#include "evaluation/expert_check.hpp"

namespace gambench::host {
namespace {

class Workflows : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { registry_.scan({GAMBENCH_TEST_FIXTURE_PLUGIN_DIR}); }
  static PluginRegistry registry_;
  std::ostringstream log_;
  ProgressLine progress_{log_, false};
};
PluginRegistry Workflows::registry_;

TEST_F(Workflows, HeldOutDemosComeLastAndLeaveTheTrainingDemosAsTheyWere) {
  const DemoCollection plain = collect_demonstrations(registry_, {"fixture_task", 3, 0, 5, 0, {}}, progress_);
  const DemoCollection with_held_out = collect_demonstrations(registry_, {"fixture_task", 3, 2, 5, 0, {}}, progress_);
  ASSERT_EQ(plain.dataset.demos.size(), 3u);
  ASSERT_EQ(with_held_out.dataset.demos.size(), 5u);
  for (std::size_t d = 0; d < 3; ++d) {
    EXPECT_FALSE(with_held_out.dataset.demos[d].held_out);
    ASSERT_EQ(with_held_out.dataset.demos[d].actions.size(), plain.dataset.demos[d].actions.size());
    for (std::size_t i = 0; i < plain.dataset.demos[d].actions.size(); ++i) {
      EXPECT_EQ(with_held_out.dataset.demos[d].actions[i].position, plain.dataset.demos[d].actions[i].position);
    }
  }
  EXPECT_TRUE(with_held_out.dataset.demos[3].held_out);
  EXPECT_TRUE(with_held_out.dataset.demos[4].held_out);
  EXPECT_EQ(with_held_out.attempts, 5);
  EXPECT_EQ(with_held_out.discarded, 0);
  EXPECT_EQ(with_held_out.file_info.task, "fixture_task");
  EXPECT_EQ(with_held_out.file_info.metadata.at("held_out"), 2);
  EXPECT_GT(with_held_out.steps(), plain.steps());
}

// A row with fewer demos than the shared set trains on its first ones: they must be
// the demos a set of that size holds.
TEST_F(Workflows, TheFirstDemosOfALargerSetAreTheSmallerSet) {
  const DemoCollection small = collect_demonstrations(registry_, {"fixture_task", 2, 1, 5, 0, {}}, progress_);
  const DemoCollection large = collect_demonstrations(registry_, {"fixture_task", 4, 1, 5, 0, {}}, progress_);
  ASSERT_EQ(large.dataset.demos.size(), 5u);
  for (std::size_t d = 0; d < 2; ++d) {
    EXPECT_EQ(large.dataset.demos[d].spec.seed, small.dataset.demos[d].spec.seed);
    ASSERT_EQ(large.dataset.demos[d].actions.size(), small.dataset.demos[d].actions.size());
    EXPECT_EQ(large.dataset.demos[d].actions.back().position, small.dataset.demos[d].actions.back().position);
  }
  EXPECT_FALSE(large.dataset.demos[2].held_out);  // a training demo there, held out in the small set
  EXPECT_TRUE(small.dataset.demos[2].held_out);
}

TEST_F(Workflows, AnExpertIsCheckedOnEveryGridEpisodeOfEveryNoiseSeed) {
  const ExpertCheck check = check_expert(registry_, "fixture_task", 2, {}, progress_);
  EXPECT_EQ(check.tally.n, 8);  // 4 grid configurations x 2 noise seeds
  EXPECT_EQ(check.tally.success, 8);
  EXPECT_TRUE(check.trusted());
  ASSERT_EQ(check.episodes.size(), 8u);
  EXPECT_EQ(check.episodes[0].at("expert_seed"), kFirstExpertSeed);
  EXPECT_EQ(check.episodes[7].at("expert_seed"), kFirstExpertSeed + 7);
  EXPECT_EQ(check.episodes[0].at("strategy"), "straight");
}

TEST_F(Workflows, AnExpertIsTrustedFromNinetyFivePercent) {
  ExpertCheck check;
  check.tally.n = 100;
  check.tally.success = 94;
  EXPECT_FALSE(check.trusted());
  check.tally.success = 95;
  EXPECT_TRUE(check.trusted());
}

TEST_F(Workflows, AllNamesEveryLoadedTask) {
  const auto names = resolve_task_names(registry_, {"all"});
  EXPECT_NE(std::find(names.begin(), names.end(), "fixture_task"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "fixture_task_b"), names.end());
  EXPECT_EQ(resolve_task_names(registry_, {"fixture_task"}), std::vector<std::string>{"fixture_task"});
}

}  // namespace
}  // namespace gambench::host
