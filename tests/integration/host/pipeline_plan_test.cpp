// How an experiment expands to cached artefacts: keys are stable, and change exactly
// where what they determine changes.
#include "core/pipeline.hpp"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>

namespace gambench::host {
namespace {

namespace fs = std::filesystem;

std::string experiment_text(const std::string& extra_config, const std::string& noise_seeds) {
  return R"([experiment]
name = "plan_fixture"
tasks = ["fixture_task"]
reference = "a"
training_seeds = [0, 1]
noise_seeds = )" + noise_seeds + R"(

[[variant]]
id = "a"
policy = "fixture_policy"
config = { horizon = 30 )" + extra_config + R"( }

[[variant]]
id = "b"
policy = "fixture_policy"
config = { horizon = 30 }
)";
}

class PipelinePlanning : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { registry_.scan({GAMBENCH_TEST_FIXTURE_PLUGIN_DIR}); }
  PipelinePlan plan(const std::string& extra_config, const std::string& noise_seeds = "[0]") {
    const fs::path path = fs::temp_directory_path() / "gambench_pipeline_plan.toml";
    std::ofstream(path) << experiment_text(extra_config, noise_seeds);
    return plan_pipeline(load_experiment(path, registry_, false, {}), registry_, "/cache", "/results");
  }
  static PluginRegistry registry_;
};
PluginRegistry PipelinePlanning::registry_;

TEST_F(PipelinePlanning, ExpandsToVariantTimesSeedCellsWithStableKeys) {
  const PipelinePlan first = plan("");
  const PipelinePlan again = plan("");
  ASSERT_EQ(first.cells.size(), 4u);
  EXPECT_EQ(first.cells[1].name(), "a/seed1");
  EXPECT_EQ(first.results, fs::path("/results/plan_fixture"));
  ASSERT_EQ(first.demos.size(), 1u);
  EXPECT_EQ(first.demos[0].key, again.demos[0].key);
  for (std::size_t i = 0; i < first.cells.size(); ++i) {
    EXPECT_EQ(first.cells[i].cell_key, again.cells[i].cell_key);
    EXPECT_EQ(first.cells[i].checkpoint.parent_path(), fs::path("/cache/checkpoints"));
  }
  // Variants a and b have the same config here, so the same checkpoint per seed, but
  // each training seed is its own checkpoint.
  EXPECT_EQ(first.cells[0].checkpoint_key, first.cells[2].checkpoint_key);
  EXPECT_NE(first.cells[0].checkpoint_key, first.cells[1].checkpoint_key);
}

TEST_F(PipelinePlanning, AConfigChangeChangesOnlyThatVariantsCheckpoints) {
  const PipelinePlan base = plan("");
  const PipelinePlan changed = plan(", train.steps = 7");
  EXPECT_NE(base.cells[0].checkpoint_key, changed.cells[0].checkpoint_key);
  EXPECT_NE(base.cells[0].cell_key, changed.cells[0].cell_key);
  EXPECT_EQ(base.cells[2].checkpoint_key, changed.cells[2].checkpoint_key);
  EXPECT_EQ(base.cells[2].cell_key, changed.cells[2].cell_key);
}

TEST_F(PipelinePlanning, MoreNoiseSeedsReevaluateButReuseCheckpointsAndDemos) {
  const PipelinePlan base = plan("");
  const PipelinePlan more = plan("", "[0, 1]");
  EXPECT_EQ(base.demos[0].key, more.demos[0].key);
  EXPECT_EQ(base.cells[0].checkpoint_key, more.cells[0].checkpoint_key);
  EXPECT_NE(base.cells[0].cell_key, more.cells[0].cell_key);
}

TEST_F(PipelinePlanning, UnknownCellIsNamedWithTheKnownOnes) {
  const PipelinePlan p = plan("");
  try {
    find_cell(p, "c", 0);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "experiment 'plan_fixture' has no cell c/seed0 (cells: a/seed0, a/seed1, b/seed0, b/seed1)");
  }
}

}  // namespace
}  // namespace gambench::host
