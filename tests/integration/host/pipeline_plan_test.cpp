// How an experiment expands to cached artefacts: keys are stable, and change exactly
// where what they determine changes.
#include "core/pipeline.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <gtest/gtest.h>
#include <unistd.h>

#include "core/pipeline_executor.hpp"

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

// What is missing is read from the cache alone, and each child's command line repeats
// what it needs to plan the same experiment.
TEST_F(PipelinePlanning, MissingWorkComesFromTheCacheAndChildrenRepeatTheScale) {
  const fs::path cache = fs::temp_directory_path() / ("gambench_missing_work_" + std::to_string(::getpid()));
  fs::remove_all(cache);
  const fs::path file = fs::temp_directory_path() / "gambench_pipeline_missing.toml";
  std::ofstream(file) << experiment_text("", "[0]");
  const PipelinePlan p = plan_pipeline(load_experiment(file, registry_, false, {}), registry_, cache, "/results");
  MissingWork missing = missing_work(p);
  EXPECT_EQ(missing.demos.size(), 1u);
  EXPECT_EQ(missing.cells.size(), 4u);
  fs::create_directories(p.demos[0].path.parent_path());
  std::ofstream(p.demos[0].path) << "x";
  fs::create_directories(p.cells[1].result.parent_path());
  std::ofstream(p.cells[1].result) << "{}";
  missing = missing_work(p);
  EXPECT_TRUE(missing.demos.empty());
  ASSERT_EQ(missing.cells.size(), 3u);
  EXPECT_EQ(missing.cells[0]->name(), "a/seed0");
  EXPECT_EQ(missing.cells[1]->name(), "b/seed0");

  const ChildInvocation invocation{"/bin/gambench", {"/plugins"}, file, {"--smoke", "--noise-seeds", "0"}};
  EXPECT_EQ(invocation.cell_argv(p, p.cells[3]),
            (std::vector<std::string>{"/bin/gambench", "--plugin-dir", "/plugins", "cell", file.string(), "--variant",
                                      "b", "--training-seed", "1", "--cache", cache.string(), "--smoke",
                                      "--noise-seeds", "0"}));
  const auto collect = invocation.collect_argv(p, p.demos[0]);
  EXPECT_EQ(collect.at(3), "collect");
  EXPECT_EQ(collect.back(), p.demos[0].path.string());
  fs::remove_all(cache);
}

// A cell recorded under a results folder (or one kept aside a level deeper) with the
// same content-keyed name fills the cache; a cell of another key, a file that is not
// JSON, or one buried deeper, does not.
TEST_F(PipelinePlanning, RecordedCellsWithTheSameKeyAreRestoredIntoTheCache) {
  const fs::path dir = fs::temp_directory_path() / ("gambench_restore_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const fs::path file = dir / "plan.toml";
  fs::create_directories(dir);
  std::ofstream(file) << experiment_text("", "[0]");
  const PipelinePlan p =
      plan_pipeline(load_experiment(file, registry_, false, {}), registry_, dir / "cache", dir / "results");
  const fs::path other_experiment = dir / "results" / "another_table" / "cells";
  fs::create_directories(other_experiment);
  std::ofstream(other_experiment / p.cells[2].result.filename()) << R"({"episodes": []})";
  std::ofstream(other_experiment / p.cells[3].result.filename()) << "{truncated";
  std::ofstream(other_experiment / ("a-s0-0000000000000000.json")) << "{}";
  const fs::path kept_aside = dir / "results" / "in-progress" / "plan_fixture" / "cells";
  fs::create_directories(kept_aside);
  std::ofstream(kept_aside / p.cells[1].result.filename()) << "{}";
  const fs::path too_deep = dir / "results" / "a" / "b" / "c" / "cells";
  fs::create_directories(too_deep);
  std::ofstream(too_deep / p.cells[0].result.filename()) << "{}";

  const std::vector<fs::path> folders = recorded_cell_folders(p);
  EXPECT_EQ(recorded_copy(folders, p.cells[2]), other_experiment / p.cells[2].result.filename());
  EXPECT_FALSE(recorded_copy(folders, p.cells[0]).has_value());
  EXPECT_EQ(recorded_copy(folders, p.cells[1]), kept_aside / p.cells[1].result.filename());
  EXPECT_EQ(restore_recorded_cells(p), 2u);
  ASSERT_TRUE(fs::exists(p.cells[2].result));
  EXPECT_TRUE(fs::exists(p.cells[1].result));
  std::ifstream restored(p.cells[2].result);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(restored), {}), R"({"episodes": []})");
  EXPECT_FALSE(fs::exists(p.cells[0].result));
  EXPECT_FALSE(fs::exists(p.cells[3].result));
  const MissingWork missing = missing_work(p);
  EXPECT_EQ(missing.cells.size(), 2u);
  EXPECT_EQ(restore_recorded_cells(p), 0u);
  fs::remove_all(dir);
}

// A run's cells read the copy, so editing the file mid-run changes nothing planned.
TEST(ExperimentSnapshot, CopyIsKeyedByContentAndOutlivesEditsOfTheOriginal) {
  const fs::path dir = fs::temp_directory_path() / ("gambench_snapshot_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "table.toml";
  std::ofstream(file) << experiment_text("", "[0]");
  const fs::path first = snapshot_experiment_file(file, dir / "cache");
  EXPECT_TRUE(first.is_absolute());
  EXPECT_EQ(first.parent_path(), fs::absolute(dir / "cache" / "experiments"));
  EXPECT_EQ(first.filename().string().rfind("table-", 0), 0u) << first;
  EXPECT_EQ(snapshot_experiment_file(file, dir / "cache"), first);  // same content, same copy

  std::ofstream(file) << experiment_text("", "[0, 1]");
  const fs::path second = snapshot_experiment_file(file, dir / "cache");
  EXPECT_NE(second, first);
  std::ifstream in(first);
  const std::string kept((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(kept, experiment_text("", "[0]"));
  EXPECT_THROW(snapshot_experiment_file(dir / "missing.toml", dir / "cache"), std::runtime_error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gambench::host
