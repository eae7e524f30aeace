// How an experiment expands to cached artefacts: keys are stable, and change exactly
// where what they determine changes.
#include "pipeline/pipeline.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "files/run_metadata.hpp"
#include "pipeline/experiment_status.hpp"
#include "pipeline/pipeline_executor.hpp"
#include "report/result_tables.hpp"
#include "../../support/expect_throws_message.hpp"

namespace gambench::host {
namespace {

using ::testing::HasSubstr;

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
  // A temporary file of this test's own: ctest runs each test in a process of its own,
  // several at once, and a file they share is read while another rewrites it.
  static fs::path own_file(const std::string& stem) {
    return fs::temp_directory_path() / (stem + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() +
                                        "_" + std::to_string(::getpid()) + ".toml");
  }
  PipelinePlan plan(const std::string& extra_config, const std::string& noise_seeds = "[0]") {
    const fs::path path = own_file("gambench_pipeline_plan");
    std::ofstream(path) << experiment_text(extra_config, noise_seeds);
    return plan_pipeline(load_experiment(path, registry_, false, {}), registry_, "/cache", "/results");
  }
  // The plan of a fresh folder `dir` holding the experiment file, its cache and results.
  PipelinePlan plan_in(const fs::path& dir, const std::string& extra_config) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path file = dir / "plan.toml";
    std::ofstream(file) << experiment_text(extra_config, "[0]");
    return plan_pipeline(load_experiment(file, registry_, false, {}), registry_, dir / "cache", dir / "results");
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

// Row a with data = {...}: its own demo counts.
std::string with_data_on_a(const std::string& data) {
  std::string text = experiment_text("", "[0]");
  return text.replace(text.find("config = { horizon = 30"), 0, "data = " + data + "\n");
}

TEST_F(PipelinePlanning, RowsWithTheirOwnDemoCountsShareTheLargestSetAndAreKeyedByTheirPrefix) {
  const PipelinePlan base = plan("");
  const auto plan_of = [&](const std::string& text) {
    const fs::path path = own_file("gambench_pipeline_plan_data");
    std::ofstream(path) << text;
    return plan_pipeline(load_experiment(path, registry_, false, {}), registry_, "/cache", "/results");
  };
  // Fewer demos for a: the shared set and b's keys stay as they were.
  const PipelinePlan fewer = plan_of(with_data_on_a("{ demos_per_task = 25 }"));
  EXPECT_EQ(fewer.demos[0].key, base.demos[0].key);
  EXPECT_EQ(fewer.demos[0].counts, (DemoCounts{50, 5}));
  EXPECT_NE(fewer.cells[0].demos, fewer.demos[0].counts);
  EXPECT_EQ(fewer.cells[0].demos, (DemoCounts{25, 5}));
  EXPECT_NE(fewer.cells[0].checkpoint_key, base.cells[0].checkpoint_key);
  EXPECT_EQ(fewer.cells[2].demos, fewer.demos[0].counts);
  EXPECT_EQ(fewer.cells[2].checkpoint_key, base.cells[2].checkpoint_key);
  // More demos for a: one larger set, collected whole; b trains on its first 50.
  const PipelinePlan more = plan_of(with_data_on_a("{ demos_per_task = 200 }"));
  EXPECT_NE(more.demos[0].key, base.demos[0].key);
  EXPECT_EQ(more.demos[0].counts, (DemoCounts{200, 5}));
  EXPECT_EQ(more.cells[0].demos, more.demos[0].counts);
  EXPECT_NE(more.cells[2].demos, more.demos[0].counts);
  EXPECT_EQ(more.cells[2].demos, (DemoCounts{50, 5}));
  EXPECT_NE(more.cells[2].checkpoint_key, base.cells[2].checkpoint_key);
  const ChildInvocation invocation{"/bin/gambench", {}, {}, "/x.toml", {}};
  const auto argv = invocation.collect_argv(more, more.demos[0]);
  EXPECT_EQ(*(std::find(argv.begin(), argv.end(), "--episodes") + 1), "200");
}

// A row evaluated with temporal ensembling shares the other row's checkpoints: only its
// evaluation, and so its cell key, differs.
TEST_F(PipelinePlanning, ARowsOwnEvaluationSharesTheCheckpointButNotTheCell) {
  const PipelinePlan base = plan("");
  const fs::path path = own_file("gambench_pipeline_plan_evaluation");
  std::string text = experiment_text("", "[0]");
  std::ofstream(path) << text.replace(text.find("config = { horizon = 30"), 0,
                                      "evaluation = { temporal_ensemble = 0.01 }\n");
  const PipelinePlan ensembled = plan_pipeline(load_experiment(path, registry_, false, {}), registry_, "/cache", "/results");
  EXPECT_EQ(ensembled.cells[0].checkpoint_key, base.cells[0].checkpoint_key);
  EXPECT_NE(ensembled.cells[0].cell_key, base.cells[0].cell_key);
  EXPECT_EQ(ensembled.cells[0].evaluation.temporal_ensemble, 0.01);
  EXPECT_EQ(ensembled.cells[2].cell_key, base.cells[2].cell_key);
  EXPECT_EQ(experiment_description(ensembled).at("rows").at(0).at("evaluation").at("temporal_ensemble"), 0.01);
  EXPECT_FALSE(experiment_description(ensembled).at("rows").at(1).contains("evaluation"));
}

// Without suites a cell's key hashes the checkpoint and the evaluation of every task
// alone: the keys of tables recorded before suites existed stay what they were.
TEST_F(PipelinePlanning, WithoutSuitesTheCellKeyIsTheCheckpointAndEveryTasksEvaluation) {
  const PipelinePlan p = plan("");
  EXPECT_EQ(p.cells[0].suite, "");
  EXPECT_EQ(p.cells[0].tasks, (std::vector<std::string>{"fixture_task"}));
  const nlohmann::json evaluation = {{"tasks", {"fixture_task"}}, {"noise_seeds", {0}}, {"shifts", {"none"}}};
  EXPECT_EQ(p.cells[0].cell_key, content_key({{"checkpoint", p.cells[0].checkpoint_key}, {"evaluation", evaluation}}));
  EXPECT_EQ(p.cells[0].result.filename().string(), "a-s0-" + p.cells[0].cell_key + ".json");
}

// With suites, one cell per variant, suite and seed: it trains on its suite's demo
// sets only, and its child is told the suite.
TEST_F(PipelinePlanning, SuitesExpandToACellPerVariantSuiteAndSeed) {
  std::string text = experiment_text("", "[0]");
  text.replace(text.find("tasks = [\"fixture_task\"]\n"), 24, "");
  text += "\n[[suite]]\nid = \"one\"\ntasks = [\"fixture_task\"]\n\n[[suite]]\nid = \"two\"\ntasks = [\"fixture_task_b\"]\n";
  const fs::path file = own_file("gambench_pipeline_suites");
  std::ofstream(file) << text;
  const PipelinePlan p = plan_pipeline(load_experiment(file, registry_, false, {}), registry_, "/cache", "/results");
  ASSERT_EQ(p.cells.size(), 8u);  // 2 variants x 2 suites x 2 seeds
  ASSERT_EQ(p.demos.size(), 2u);
  EXPECT_EQ(p.cells[1].name(), "a/one/seed1");
  EXPECT_EQ(p.cells[2].name(), "a/two/seed0");
  EXPECT_EQ(p.cells[2].tasks, (std::vector<std::string>{"fixture_task_b"}));
  EXPECT_NE(p.cells[0].checkpoint_key, p.cells[2].checkpoint_key);
  EXPECT_EQ(p.cells[2].result.filename().string(), "a-two-s0-" + p.cells[2].cell_key + ".json");
  EXPECT_EQ(find_cell(p, "b", "two", 1).name(), "b/two/seed1");
  const ChildInvocation invocation{"/bin/gambench", {}, {}, file, {}};
  const auto argv = invocation.cell_argv(p, p.cells[2]);
  const auto suite = std::find(argv.begin(), argv.end(), "--suite");
  ASSERT_NE(suite, argv.end());
  EXPECT_EQ(*(suite + 1), "two");
}

TEST_F(PipelinePlanning, UnknownCellIsNamedWithTheKnownOnes) {
  const PipelinePlan p = plan("");
  GAMBENCH_EXPECT_THROWS_MESSAGE(
      find_cell(p, "c", "", 0), std::invalid_argument,
      ::testing::StrEq("experiment 'plan_fixture' has no cell c/seed0 (cells: a/seed0, a/seed1, b/seed0, b/seed1)"));
}

// What is missing is read from the cache alone, and each child's command line repeats
// what it needs to plan the same experiment.
TEST_F(PipelinePlanning, MissingWorkComesFromTheCacheAndChildrenRepeatTheScale) {
  const fs::path cache = fs::temp_directory_path() / ("gambench_missing_work_" + std::to_string(::getpid()));
  fs::remove_all(cache);
  const fs::path file = own_file("gambench_pipeline_missing");
  std::ofstream(file) << experiment_text("", "[0]");
  const PipelinePlan p = plan_pipeline(load_experiment(file, registry_, false, {}), registry_, cache, "/results");
  MissingWork missing = missing_work(p);
  EXPECT_EQ(missing.demos.size(), 1u);
  EXPECT_EQ(missing.cells.size(), 4u);
  fs::create_directories(p.demos[0].path.parent_path());
  std::ofstream(p.demos[0].path) << "x";
  fs::create_directories(p.cells[1].result.parent_path());
  std::ofstream(p.cells[1].result)
      << nlohmann::json{{"data", {{"cell", {{"cell_key", p.cells[1].cell_key}}}, {"episodes", nlohmann::json::array()}}}}
             .dump();
  missing = missing_work(p);
  EXPECT_TRUE(missing.demos.empty());
  ASSERT_EQ(missing.cells.size(), 3u);
  EXPECT_EQ(missing.cells[0]->name(), "a/seed0");
  EXPECT_EQ(missing.cells[1]->name(), "b/seed0");

  ScaleOverrides scale;
  scale.smoke = true;
  scale.noise_seeds = {0};
  const ChildInvocation invocation{"/bin/gambench", {"/plugins"}, {"/tasks"}, file, scale};
  const auto argv = invocation.cell_argv(p, p.cells[3]);
  EXPECT_EQ(
      std::vector<std::string>(argv.begin(), argv.end() - 2),
      (std::vector<std::string>{"/bin/gambench", "--plugin-dir", "/plugins", "--task-dir", "/tasks", "cell",
                                file.string(), "--variant", "b", "--training-seed", "1", "--cache", cache.string()}));
  EXPECT_EQ(argv.end()[-2], "--scale");
  EXPECT_EQ(parse_scale_overrides(argv.back(), "--scale"), scale);  // the child gets the same value
  const ChildInvocation file_scale{"/bin/gambench", {}, {}, file, {}};
  EXPECT_EQ(file_scale.cell_argv(p, p.cells[3]).back(), cache.string());  // no --scale at the file's own
  const auto collect = invocation.collect_argv(p, p.demos[0]);
  EXPECT_EQ(collect.at(5), "collect");
  EXPECT_EQ(collect.back(), p.demos[0].path.string());
  fs::remove_all(cache);
}

// A cell recorded under a results folder (or one kept aside a level deeper) with the
// same content-keyed name fills the cache; a cell of another key, a file that is not
// JSON, or one buried deeper, does not.
TEST_F(PipelinePlanning, RecordedCellsWithTheSameKeyAreRestoredIntoTheCache) {
  const fs::path dir = fs::temp_directory_path() / ("gambench_restore_" + std::to_string(::getpid()));
  // Variants of different configs: no cell shares another's key.
  const PipelinePlan p = plan_in(dir, ", train.steps = 7");
  auto result_of = [](const CellPlan& cell) {
    return nlohmann::json{{"data", {{"cell", {{"cell_key", cell.cell_key}}}, {"episodes", nlohmann::json::array()}}}}
        .dump();
  };
  const fs::path other_experiment = dir / "results" / "another_table" / "cells";
  fs::create_directories(other_experiment);
  std::ofstream(other_experiment / p.cells[2].result.filename()) << result_of(p.cells[2]);
  std::ofstream(other_experiment / p.cells[3].result.filename()) << "{truncated";
  std::ofstream(other_experiment / ("a-s0-0000000000000000.json")) << "{}";
  const fs::path kept_aside = dir / "results" / "in-progress" / "plan_fixture" / "cells";
  fs::create_directories(kept_aside);
  std::ofstream(kept_aside / p.cells[1].result.filename()) << result_of(p.cells[1]);
  const fs::path too_deep = dir / "results" / "a" / "b" / "c" / "cells";
  fs::create_directories(too_deep);
  std::ofstream(too_deep / p.cells[0].result.filename()) << result_of(p.cells[0]);

  const std::vector<fs::path> folders = recorded_cell_folders(p);
  EXPECT_EQ(recorded_copy(folders, p.cells[2]), other_experiment / p.cells[2].result.filename());
  EXPECT_FALSE(recorded_copy(folders, p.cells[0]).has_value());
  EXPECT_EQ(recorded_copy(folders, p.cells[1]), kept_aside / p.cells[1].result.filename());
  EXPECT_EQ(restore_recorded_cells(p).recorded, 2u);
  ASSERT_TRUE(fs::exists(p.cells[2].result));
  EXPECT_TRUE(fs::exists(p.cells[1].result));
  std::ifstream restored(p.cells[2].result);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(restored), {}), result_of(p.cells[2]));
  EXPECT_FALSE(fs::exists(p.cells[0].result));
  EXPECT_FALSE(fs::exists(p.cells[3].result));
  const MissingWork missing = missing_work(p);
  EXPECT_EQ(missing.cells.size(), 2u);
  const RestoredCells again = restore_recorded_cells(p);
  EXPECT_EQ(again.recorded, 0u);
  EXPECT_EQ(again.shared, 0u);
  fs::remove_all(dir);
}

// A table recorded aside into results/in-progress finds the finished tables' cells in
// results/ (its reference row may be theirs) as well as its own.
TEST_F(PipelinePlanning, ATableRecordedInProgressFindsTheFinishedTablesCells) {
  const fs::path dir = fs::temp_directory_path() / ("gambench_in_progress_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "plan.toml") << experiment_text("", "[0]");
  const PipelinePlan p =
      plan_pipeline(load_experiment(dir / "plan.toml", registry_, false, {}), registry_, dir / "cache",
                    dir / "results" / "in-progress");
  for (const fs::path& folder : {dir / "results" / "ablation" / "cells", dir / "results" / "in-progress" / "x" / "cells"}) {
    fs::create_directories(folder);
  }
  EXPECT_EQ(recorded_cell_folders(p), (std::vector<fs::path>{dir / "results" / "ablation" / "cells",
                                                             dir / "results" / "in-progress" / "x" / "cells"}));
  fs::remove_all(dir);
}

// Variants a and b of one config have the same key per seed: b's cell is a's episodes
// under b's name, found in the cache or a recorded folder; a file of that name that is
// not a cell result of the key is named and not used.
TEST_F(PipelinePlanning, ACellOfTheSameKeyUnderAnotherVariantIsCopiedAndRelabelled) {
  const fs::path dir = fs::temp_directory_path() / ("gambench_same_key_" + std::to_string(::getpid()));
  const PipelinePlan p = plan_in(dir, "");
  const CellPlan& a0 = p.cells[0];
  const CellPlan& a1 = p.cells[1];
  const CellPlan& b0 = p.cells[2];
  const CellPlan& b1 = p.cells[3];
  ASSERT_EQ(a0.cell_key, b0.cell_key);
  const nlohmann::json a0_result = {
      {"context", {{"git_commit", "abc"}}},
      {"data",
       {{"experiment", "other_table"},
        {"cell", {{"variant", "a"}, {"label", "row a"}, {"training_seed", 0}, {"cell_key", a0.cell_key}}},
        {"episodes", nlohmann::json::array({{{"success", true}}})}}}};
  fs::create_directories(a0.result.parent_path());
  std::ofstream(a0.result) << a0_result.dump();
  // A recorded a1 of the right name but without its key inside.
  const fs::path recorded = dir / "results" / "other_table" / "cells";
  fs::create_directories(recorded);
  std::ofstream(recorded / a1.result.filename()) << R"({"data": {"cell": {"cell_key": "0"}}})";

  const std::vector<fs::path> files = finished_cell_files(p, recorded_cell_folders(p));
  EXPECT_EQ(same_key_result(files, b0), a0.result);
  EXPECT_EQ(same_key_result(files, b1), recorded / a1.result.filename());
  EXPECT_FALSE(same_key_result(files, a0).has_value()) << "a cell is not its own twin";

  testing::internal::CaptureStderr();
  const RestoredCells restored = restore_recorded_cells(p);
  const std::string warnings = testing::internal::GetCapturedStderr();
  EXPECT_EQ(restored.recorded, 0u);  // a1's name is its key, but the file inside is not of that key
  EXPECT_EQ(restored.shared, 1u);    // b0 from a0; b1's twin a1 is the bad copy
  EXPECT_THAT(warnings, HasSubstr("recorded cell " + (recorded / a1.result.filename()).string() + " is unusable (its key is 0, not " +
                          a1.cell_key + "); not restored"))
      << warnings;
  ASSERT_TRUE(fs::exists(b0.result));
  const nlohmann::json b0_result = read_json_file(b0.result);
  EXPECT_EQ(b0_result.at("data").at("experiment"), "plan_fixture");
  EXPECT_EQ(b0_result.at("data").at("cell").at("variant"), "b");
  EXPECT_EQ(b0_result.at("data").at("cell").at("same_as"), a0.result.filename().string());
  EXPECT_EQ(b0_result.at("data").at("episodes"), a0_result.at("data").at("episodes"));
  EXPECT_EQ(b0_result.at("context"), a0_result.at("context"));
  EXPECT_FALSE(fs::exists(b1.result));
  EXPECT_THAT(warnings, HasSubstr("is not a cell result of key " + b1.cell_key + "; not used for b/seed1"))
      << warnings;
  fs::remove_all(dir);
}

// The recorded cell files of `plan`, as `gambench run` writes their key parts.
void record_table(const PipelinePlan& plan) {
  fs::create_directories(plan.results / "cells");
  std::ofstream(plan.results / "experiment.json") << experiment_description(plan).dump();
  for (const auto& cell : plan.cells) {
    const nlohmann::json result = {
        {"context", {{"config", to_json(cell.config)}, {"build_fingerprint", cell.fingerprint}}},
        {"data",
         {{"cell",
           {{"variant", cell.variant}, {"policy", cell.policy}, {"training_seed", cell.training_seed},
            {"cell_key", cell.cell_key}}}}}};
    std::ofstream(plan.results / "cells" / cell.result.filename()) << result.dump();
  }
}

// A recorded table is current while every cell's key is the planned one. A new value
// that every row inherits (given with --set, as a changed policy default would reach
// the resolved config) makes every cell stale, named by the key that moved; a cell
// whose config, data and evaluation still match but whose key does not comes from
// other library bytes; a cell file that is gone makes the table incomplete.
TEST_F(PipelinePlanning, ARecordedTableTurnsStaleNamingTheCause) {
  const fs::path dir = fs::temp_directory_path() / ("gambench_status_" + std::to_string(::getpid()));
  const PipelinePlan p = plan_in(dir, ", train.steps = 7");
  record_table(p);
  EXPECT_EQ(experiment_status(p, p.results).summary(), "current (4/4 cells)");
  EXPECT_EQ(recorded_table_status(p.results, registry_).summary(), "current (4/4 cells)");

  const Experiment changed = load_experiment(dir / "plan.toml", registry_, false, {"train.learning_rate=0.01"});
  const ExperimentStatus stale = experiment_status(plan_pipeline(changed, registry_, dir / "cache", dir / "results"), p.results);
  ASSERT_EQ(stale.stale.size(), 4u);
  EXPECT_EQ(stale.stale[0].name, "a/seed0");
  EXPECT_EQ(stale.stale[0].causes, std::vector<std::string>{"config (train.learning_rate)"});
  EXPECT_EQ(stale.summary(), "stale: 4 of 4 cells would be recomputed (config (train.learning_rate): 4)");

  const fs::path a1 = p.results / "cells" / p.cells[1].result.filename();
  nlohmann::json other_library = read_json_file(a1);
  other_library["data"]["cell"]["cell_key"] = "0123456789abcdef";
  std::ofstream(a1) << other_library.dump();
  fs::remove(p.results / "cells" / p.cells[3].result.filename());
  const ExperimentStatus mixed = experiment_status(p, p.results);
  ASSERT_EQ(mixed.stale.size(), 1u);
  EXPECT_EQ(mixed.stale[0].causes, std::vector<std::string>{"library bytes"});
  EXPECT_EQ(mixed.missing, std::vector<std::string>{"b/seed1"});
  EXPECT_EQ(mixed.summary(),
            "stale: 1 of 4 cells would be recomputed (library bytes: 1); incomplete: 3 of 4 cells recorded");

  // A table keyed by another hash is stale for that reason, whatever else matches.
  nlohmann::json description = read_json_file(p.results / "experiment.json");
  description.erase("key_scheme");
  std::ofstream(p.results / "experiment.json") << description.dump();
  const ExperimentStatus old_hash = experiment_status(p, p.results);
  ASSERT_EQ(old_hash.stale.size(), 1u);  // a1: the others' keys still match
  EXPECT_EQ(old_hash.stale[0].causes, std::vector<std::string>{"content-key hash"});

  fs::remove(dir / "plan.toml");
  EXPECT_THAT(table_status_line(p.results, registry_), HasSubstr("unknown: " + p.results.string() + ": its experiment file"));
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
