#include "config/experiment.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "config/config_loader.hpp"
#include "config/row_differences.hpp"
#include "pipeline/pipeline.hpp"
#include "pipeline/pipeline_executor.hpp"

namespace gambench::host {
namespace {

using ::testing::HasSubstr;

namespace fs = std::filesystem;

// What follows `flag` on the command line that collects the plan's first demo set
// ("(missing)" when the flag is not there).
std::string collect_argument(const fs::path& experiment_file, const PipelinePlan& plan, const std::string& flag) {
  const ChildInvocation invocation{"/bin/gambench", {}, {}, experiment_file, {}};
  const auto argv = invocation.collect_argv(plan, plan.demos[0]);
  const auto found = std::find(argv.begin(), argv.end(), flag);
  return found == argv.end() || found + 1 == argv.end() ? "(missing)" : *(found + 1);
}

const char* kValid = R"([experiment]
name = "fixture_ablation"
tasks = ["fixture_task"]
reference = "full"
training_seeds = [0, 1]

[data]
demos_per_task = 10

[smoke]
demos_per_task = 2
set = ["train.steps=3"]

[[variant]]
id = "full"
label = "Full"
policy = "fixture_policy"
[variant.config]
horizon = 30
model.width = 32

[[variant]]
id = "no_vel"
policy = "fixture_policy"
config = { horizon = 30, train.vel_loss = false }
)";

class ExperimentFile : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { registry_.scan({GAMBENCH_TEST_FIXTURE_PLUGIN_DIR}); }
  fs::path write(const std::string& text) {
    const fs::path path = fs::temp_directory_path() /
                          ("gambench_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
                           ".toml");
    std::ofstream(path) << text;
    return path;
  }
  // Loads text and returns the error lines with the file name replaced by "F".
  std::string errors_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
    const fs::path path = write(text);
    try {
      load_experiment(path, registry_, false, overrides);
    } catch (const ConfigErrors& e) {
      std::string out = e.what();
      for (auto pos = out.find(path.string()); pos != std::string::npos; pos = out.find(path.string())) {
        out.replace(pos, path.string().size(), "F");
      }
      return out;
    }
    return "";
  }
  static std::string replace(std::string text, const std::string& from, const std::string& to) {
    const auto pos = text.find(from);
    if (pos == std::string::npos) throw std::runtime_error("fixture text lacks " + from);
    return text.replace(pos, from.size(), to);
  }
  static PluginRegistry registry_;
};

PluginRegistry ExperimentFile::registry_;

TEST_F(ExperimentFile, ValidFileExpandsToVariantsWithValidatedConfigs) {
  const Experiment e = load_experiment(write(kValid), registry_, false, {});
  EXPECT_EQ(e.name, "fixture_ablation");
  ASSERT_EQ(e.variants.size(), 2u);
  EXPECT_EQ(e.variants[0].label, "Full");
  EXPECT_EQ(e.variants[1].label, "no_vel");  // defaults to the id
  EXPECT_EQ(e.variants[0].config.integer("model.width"), 32);
  EXPECT_FALSE(e.variants[1].config.boolean("train.vel_loss"));
  EXPECT_EQ(e.training_seeds, (std::vector<std::int64_t>{0, 1}));
  EXPECT_EQ(e.noise_seeds, (std::vector<std::int64_t>{0, 1, 2}));  // the default
  EXPECT_EQ(e.demos_per_task, 10);
  EXPECT_EQ(e.held_out_demos_per_task, 5);  // the default
}

TEST_F(ExperimentFile, HeldOutDemosAreExtraOnesThatKeyTheDemoSetAndReachCollection) {
  const fs::path path = write(replace(kValid, "demos_per_task = 10", "demos_per_task = 10\nheld_out_demos_per_task = 3"));
  const Experiment e = load_experiment(path, registry_, false, {});
  EXPECT_EQ(e.held_out_demos_per_task, 3);
  EXPECT_EQ(e.demos_per_task, 10);
  const PipelinePlan plan = plan_pipeline(e, registry_, "/cache", "/results");
  const PipelinePlan defaults = plan_pipeline(load_experiment(write(kValid), registry_, false, {}), registry_, "/cache",
                                              "/results");
  EXPECT_NE(plan.demos[0].key, defaults.demos[0].key);
  EXPECT_EQ(collect_argument(path, plan, "--held-out"), "3");
  EXPECT_EQ(load_experiment(path, registry_, true, {}).held_out_demos_per_task, 1);  // [smoke]'s default
}

TEST_F(ExperimentFile, AWristCameraIsRecordedOnlyWithFramesAndIsPassedToCollection) {
  EXPECT_THAT(errors_of(replace(kValid, "demos_per_task = 10", "demos_per_task = 10\nwrist_camera = true")), HasSubstr("[data] wrist_camera = true records frames at image_size, which is 0; set [data] image_size > 0"));
  const fs::path path = write(replace(kValid, "demos_per_task = 10", "demos_per_task = 10\nimage_size = 32\nwrist_camera = true"));
  const Experiment with_wrist = load_experiment(path, registry_, false, {});
  EXPECT_TRUE(with_wrist.wrist_camera);
  const PipelinePlan plan = plan_pipeline(with_wrist, registry_, "/cache", "/results");
  const PipelinePlan without = plan_pipeline(load_experiment(write(replace(kValid, "demos_per_task = 10",
                                                                           "demos_per_task = 10\nimage_size = 32")),
                                                             registry_, false, {}),
                                             registry_, "/cache", "/results");
  EXPECT_NE(plan.demos[0].key, without.demos[0].key);
  EXPECT_EQ(collect_argument(path, plan, "--set"), "wrist_camera=true");
}

TEST_F(ExperimentFile, SmokeScaleAppliesItsSectionAndOverrides) {
  const Experiment e = load_experiment(write(kValid), registry_, true, {"train.learning_rate=0.5"});
  EXPECT_TRUE(e.smoke);
  EXPECT_EQ(e.demos_per_task, 2);
  EXPECT_EQ(e.training_seeds, (std::vector<std::int64_t>{0}));
  for (const auto& v : e.variants) {
    EXPECT_EQ(v.config.integer("train.steps"), 3);
    EXPECT_EQ(v.config.real("train.learning_rate"), 0.5);
  }
}

TEST_F(ExperimentFile, MisspelledPluginKeyCitesLineColumnAndSuggests) {
  EXPECT_EQ(errors_of(replace(kValid, "model.width = 32", "model.widht = 32")),
            "F:20:7: unknown key 'model.widht' for policy 'fixture_policy' (variant 'full') (did you mean "
            "'model.width'?)");
}

TEST_F(ExperimentFile, MisspelledSectionKeySuggests) {
  EXPECT_EQ(errors_of(replace(kValid, "training_seeds", "training_seed")),
            "F:5:1: unknown key 'training_seed' for [experiment] (did you mean 'training_seeds'?)");
}

TEST_F(ExperimentFile, MisspelledTopLevelTableSuggests) {
  EXPECT_EQ(errors_of(replace(kValid, "[data]", "[dta]")), "F:7:2: unknown top-level key 'dta' (did you mean 'data'?)");
}

TEST_F(ExperimentFile, UnknownPluginsAreNamedWithSuggestions) {
  EXPECT_EQ(errors_of(replace(kValid, "[\"fixture_task\"]", "[\"fixture_tsak\"]")),
            "F:3:10: unknown task plugin 'fixture_tsak' (did you mean 'fixture_task'?)");
  EXPECT_EQ(errors_of(replace(kValid, "policy = \"fixture_policy\"\n[variant", "policy = \"gam\"\n[variant")),
            "F:17:10: unknown policy plugin 'gam' (loaded: fixture_policy)");
}

TEST_F(ExperimentFile, ReferenceMustBeAVariant) {
  EXPECT_EQ(errors_of(replace(kValid, "reference = \"full\"", "reference = \"fulll\"")),
            "F:4:13: reference 'fulll' is not a variant id (did you mean 'full'?)");
}

TEST_F(ExperimentFile, ARowMayNameItsOwnReferenceAndOtherwiseGetsTheExperiments) {
  const std::string third = "\n[[variant]]\nid = \"both\"\npolicy = \"fixture_policy\"\nreference = \"no_vel\"\n"
                            "config = { horizon = 30 }\n";
  const Experiment e = load_experiment(write(std::string(kValid) + third), registry_, false, {});
  ASSERT_EQ(e.variants.size(), 3u);
  EXPECT_EQ(e.variants[0].reference, "");  // the experiment's reference row
  EXPECT_EQ(e.variants[1].reference, "full");
  EXPECT_EQ(e.variants[2].reference, "no_vel");
  EXPECT_EQ(errors_of(std::string(kValid) + replace(third, "reference = \"no_vel\"", "reference = \"no_vell\"")),
            "F:30:13: [[variant]] reference 'no_vell' is not a variant id (did you mean 'no_vel'?)");
  EXPECT_EQ(errors_of(std::string(kValid) + replace(third, "reference = \"no_vel\"", "reference = \"both\"")),
            "F:30:13: variant 'both' names itself as its reference");
}

TEST_F(ExperimentFile, RepresentationSectionNamesVariantsAndOneTrainingSeed) {
  const std::string section = "\n[representation]\nvariants = [\"full\", \"no_vel\"]\ntraining_seed = 1\n";
  const Experiment e = load_experiment(write(std::string(kValid) + section), registry_, false, {});
  EXPECT_EQ(e.representation.variants, (std::vector<std::string>{"full", "no_vel"}));
  EXPECT_EQ(e.representation.training_seed, 1);
  EXPECT_EQ(e.representation.noise_seeds, 1);
  EXPECT_TRUE(load_experiment(write(kValid), registry_, false, {}).representation.variants.empty());
  EXPECT_EQ(errors_of(std::string(kValid) + replace(section, "\"no_vel\"]", "\"no_vell\"]")),
            "F:28:21: [representation] variant 'no_vell' is not a variant id (did you mean 'no_vel'?)");
  EXPECT_EQ(errors_of(std::string(kValid) + replace(section, "training_seed = 1", "training_seed = 5")),
            "F:29:17: [representation] training_seed 5 is not one of the experiment's training seeds");
}

TEST_F(ExperimentFile, ClaimsAreReadAndTheirVariantsChecked) {
  const std::string claim = "\n[[claim]]\ntext = \"the full objective helps\"\nbetter = \"full\"\nworse = \"no_vel\"\n";
  const fs::path path = write(std::string(kValid) + claim);
  const Experiment e = load_experiment(path, registry_, false, {});
  ASSERT_EQ(e.claims.size(), 1u);
  EXPECT_EQ(e.claims[0].text, "the full objective helps");
  EXPECT_EQ(e.claims[0].better, "full");
  EXPECT_EQ(e.claims[0].worse, "no_vel");
  EXPECT_EQ(errors_of(std::string(kValid) + replace(claim, "worse = \"no_vel\"", "worse = \"no_vell\"")),
            "F:30:9: [[claim]] worse 'no_vell' is not a variant id (did you mean 'no_vel'?)");
  EXPECT_EQ(errors_of(std::string(kValid) + replace(claim, "worse = \"no_vel\"", "worse = \"full\"")),
            "F:27:1: [[claim]] compares 'full' with itself");
}

TEST_F(ExperimentFile, AnEntropyClaimNamesABoundInsteadOfAWorseRow) {
  const std::string claim = "\n[[claim]]\ntext = \"keeps both modes\"\nbetter = \"full\"\nentropy_above = 0.8\n";
  const Experiment e = load_experiment(write(std::string(kValid) + claim), registry_, false, {});
  ASSERT_EQ(e.claims.size(), 1u);
  EXPECT_TRUE(e.claims[0].worse.empty());
  EXPECT_DOUBLE_EQ(e.claims[0].entropy_above.value_or(-1), 0.8);
  const std::string both = replace(claim, "entropy_above = 0.8", "entropy_above = 0.8\nworse = \"no_vel\"");
  EXPECT_THAT(errors_of(std::string(kValid) + both), ::testing::HasSubstr("F:27:1: [[claim]] 'keeps both modes' needs worse"));
  const std::string neither = replace(claim, "entropy_above = 0.8\n", "");
  EXPECT_THAT(errors_of(std::string(kValid) + neither), ::testing::HasSubstr("one of the two"));
  EXPECT_THAT(errors_of(std::string(kValid) + replace(claim, "0.8", "1.5")), ::testing::HasSubstr("entropy_above"));
}

TEST_F(ExperimentFile, AGapClaimNamesASecondPairOfRows) {
  const std::string claim = "\n[[claim]]\ntext = \"the lead shrinks\"\nbetter = \"full\"\nworse = \"no_vel\"\n"
                            "gap_shrinks_to = [\"no_vel\", \"full\"]\n";
  const Experiment e = load_experiment(write(std::string(kValid) + claim), registry_, false, {});
  ASSERT_EQ(e.claims.size(), 1u);
  EXPECT_EQ(e.claims[0].gap_shrinks_to, (std::vector<std::string>{"no_vel", "full"}));
  EXPECT_TRUE(load_experiment(write(std::string(kValid) + replace(claim, "gap_shrinks_to = [\"no_vel\", \"full\"]\n", "")),
                              registry_, false, {})
                  .claims[0]
                  .gap_shrinks_to.empty());
  const std::string bad_pair = "F:31:18: [[claim]] 'the lead shrinks' gap_shrinks_to must be";
  for (const char* pair : {"[\"no_vel\"]", "[\"full\", \"full\"]", "[\"full\", \"no_vel\"]"}) {
    EXPECT_THAT(errors_of(std::string(kValid) + replace(claim, "[\"no_vel\", \"full\"]", pair)),
                ::testing::HasSubstr(bad_pair))
        << pair;
  }
  EXPECT_EQ(errors_of(std::string(kValid) + replace(claim, "[\"no_vel\", \"full\"]", "[\"no_vel\", \"fulll\"]")),
            "F:31:18: [[claim]] gap_shrinks_to 'fulll' is not a variant id (did you mean 'full'?)");
}

TEST_F(ExperimentFile, DuplicateVariantIdIsRefused) {
  EXPECT_EQ(errors_of(replace(kValid, "id = \"no_vel\"", "id = \"full\"")), "F:23:6: duplicate variant id 'full'");
}

TEST_F(ExperimentFile, BadOverrideNamesTheArgument) {
  EXPECT_EQ(errors_of(kValid, {"model.width=0"}),
            "--set model.width=0: key 'model.width' must be >= 1\n--set model.width=0: key 'model.width' must be >= 1");
}

// A value of the wrong type is reported where it was written, with the key and the
// table it belongs to, and never as a key that does not exist.
TEST_F(ExperimentFile, WrongTypesCiteTheirPositionAndKey) {
  EXPECT_EQ(errors_of(replace(kValid, "training_seeds = [0, 1]", "training_seeds = [0, 1]\nnoise_seeds = \"zero\"")),
            "F:6:15: key 'noise_seeds' for [experiment] must be a list of integers, got the string \"zero\"");
  EXPECT_EQ(errors_of(replace(kValid, "training_seeds = [0, 1]", "training_seeds = 3")),
            "F:5:18: key 'training_seeds' for [experiment] must be a list of integers, got the integer 3");
  EXPECT_EQ(errors_of(replace(kValid, "demos_per_task = 10", "demos_per_task = \"five\"")),
            "F:8:18: key 'demos_per_task' for [data] must be an integer, got the string \"five\"");
  EXPECT_EQ(errors_of(replace(kValid, "demos_per_task = 10", "demos_per_task = 10\nseed = 1.5")),
            "F:9:8: key 'seed' for [data] must be an integer, got the number 1.5");
  EXPECT_EQ(errors_of(replace(kValid, "tasks = [\"fixture_task\"]", "tasks = \"fixture_task\"")),
            "F:3:9: key 'tasks' for [experiment] must be a list of strings, got the string \"fixture_task\"");
}

TEST_F(ExperimentFile, ABadValueInAVariantConfigNamesTheVariantOnce) {
  EXPECT_EQ(errors_of(replace(kValid, "horizon = 30\nmodel.width = 32", "horizon = \"long\"\nmodel.width = 32")),
            "F:19:11: key 'horizon' for policy 'fixture_policy' (variant 'full') must be an integer, got the string "
            "\"long\"");
}

TEST_F(ExperimentFile, LimitsTableSetsTheTimeLimits) {
  const Experiment e = load_experiment(
      write(replace(kValid, "[smoke]", "[limits]\ncall_seconds = 2\nepisode_seconds = 30\n\n[smoke]")), registry_,
      false, {});
  EXPECT_EQ(e.limits.call_seconds, 2.0);
  EXPECT_EQ(e.limits.episode_seconds, 30.0);
  EXPECT_EQ(e.limits.cell_seconds, TimeLimits{}.cell_seconds);
  EXPECT_EQ(errors_of(replace(kValid, "[smoke]", "[limits]\ncall_seconds = 0\n\n[smoke]")),
            "F:11:16: key 'call_seconds' for [limits] must be >= 0.001");
}

// kValid with two [[suite]] tables instead of [experiment] tasks.
std::string with_suites() {
  std::string text = kValid;
  text.replace(text.find("tasks = [\"fixture_task\"]\n"), 24, "");
  return text + R"(
[[suite]]
id = "one"
label = "One"
tasks = ["fixture_task"]

[[suite]]
id = "two"
tasks = ["fixture_task_b"]
)";
}

TEST_F(ExperimentFile, SuitesGroupTasksAndMakeTheColumns) {
  const Experiment e = load_experiment(write(with_suites()), registry_, false, {});
  ASSERT_EQ(e.suites.size(), 2u);
  EXPECT_EQ(e.suites[0].label, "One");
  EXPECT_EQ(e.suites[1].label, "two");  // defaults to the id
  EXPECT_EQ(e.tasks, (std::vector<std::string>{"fixture_task", "fixture_task_b"}));
}

TEST_F(ExperimentFile, SuiteErrorsAreLocated) {
  EXPECT_EQ(errors_of(replace(with_suites(), "name = \"fixture_ablation\"",
                              "name = \"fixture_ablation\"\ntasks = [\"fixture_task\"]")),
            "F:3:9: give either [experiment] tasks or [[suite]] tables, not both");
  EXPECT_EQ(errors_of(replace(with_suites(), "tasks = [\"fixture_task_b\"]", "tasks = [\"fixture_task\"]")),
            "F:34:10: task 'fixture_task' is in more than one suite");
  EXPECT_EQ(errors_of(replace(with_suites(), "id = \"two\"", "id = \"one\"")), "F:33:6: duplicate suite id 'one'");
  EXPECT_EQ(errors_of(replace(with_suites(), "tasks = [\"fixture_task_b\"]", "tasks = []")),
            "F:34:9: suite 'two' lists no task");
  EXPECT_EQ(errors_of(std::string(kValid).substr(0, std::string(kValid).find("tasks")) +
                      std::string(kValid).substr(std::string(kValid).find("reference"))),
            "F:1:1: [experiment] needs 'tasks' (or [[suite]] tables)");
}

// Found by the experiment-file fuzzer: with both given, the task list was indexed by the
// suites' tasks, and a suite's unknown task read past its end (a segfault).
TEST_F(ExperimentFile, TasksAndSuitesTogetherWithAnUnknownSuiteTaskAreReportedNotCrashed) {
  const std::string both = replace(replace(with_suites(), "name = \"fixture_ablation\"",
                                           "name = \"fixture_ablation\"\ntasks = [\"fixture_task\"]"),
                                   "tasks = [\"fixture_task_b\"]", "tasks = [\"fixture_task_c\"]");
  EXPECT_EQ(errors_of(both), "F:35:10: unknown task plugin 'fixture_task_c' (did you mean 'fixture_task_b'?)\n"
                             "F:3:9: give either [experiment] tasks or [[suite]] tables, not both");
}

TEST_F(ExperimentFile, PaperRatesNeedOnePerColumnAndClaimsMayNameASuite) {
  const std::string claim = "\n[[claim]]\ntext = \"helps on two\"\nbetter = \"full\"\nworse = \"no_vel\"\nsuite = \"two\"\n";
  const std::string paper = "label = \"Full\"\npaper = [90.0, 80.5]";
  const Experiment e = load_experiment(write(replace(with_suites() + claim, "label = \"Full\"", paper)), registry_, false, {});
  EXPECT_EQ(e.variants[0].paper, (std::vector<double>{90.0, 80.5}));
  EXPECT_EQ(e.claims.at(0).suite, "two");
  EXPECT_EQ(errors_of(replace(with_suites(), "label = \"Full\"", "label = \"Full\"\npaper = [90.0]")),
            "F:17:9: 'paper' gives 1 rate(s); the table has 2 column(s)");
  EXPECT_EQ(errors_of(with_suites() + replace(claim, "suite = \"two\"", "suite = \"three\"")),
            "F:40:9: [[claim]] suite 'three' is not a [[suite]] id of this experiment");
}

// kValid with the second row training on its own count of demos.
std::string with_row_data(const std::string& data) {
  std::string text = kValid;
  return text.replace(text.find("config = { horizon = 30, train.vel_loss"), 0, "data = " + data + "\n");
}

TEST_F(ExperimentFile, ARowsOwnDemoCountsAreReadAndShrinkWithTheSmokeScale) {
  const Experiment e = load_experiment(write(with_row_data("{ demos_per_task = 40 }")), registry_, false, {});
  EXPECT_EQ(row_demo_counts(e, e.variants[0]), (DemoCounts{10, 5}));
  EXPECT_EQ(row_demo_counts(e, e.variants[1]), (DemoCounts{40, 5}));
  EXPECT_EQ(shared_demo_counts(e), (DemoCounts{40, 5}));
  // [smoke] has 2 of the file's 10 demos, so the row's 40 become 8.
  const Experiment smoke = load_experiment(write(with_row_data("{ demos_per_task = 40 }")), registry_, true, {});
  EXPECT_EQ(row_demo_counts(smoke, smoke.variants[1]), (DemoCounts{8, 1}));
  const Experiment held = load_experiment(write(with_row_data("{ held_out_demos_per_task = 9 }")), registry_, false, {});
  EXPECT_EQ(row_demo_counts(held, held.variants[1]), (DemoCounts{10, 9}));
}

TEST_F(ExperimentFile, ARowsOwnDemoCountsDifferFromItsReferenceAsAFactor) {
  const Experiment e = load_experiment(write(with_row_data("{ demos_per_task = 40 }")), registry_, false, {});
  const auto rows = differences_from_reference(e);
  ASSERT_EQ(rows.size(), 1u);
  ASSERT_EQ(rows[0].differences.size(), 3u);  // the data, model.width and train.vel_loss
  EXPECT_EQ(rows[0].differences[0].key, "data.demos_per_task");
  EXPECT_EQ(rows[0].differences[0].reference, "10");
  EXPECT_EQ(rows[0].differences[0].row, "40");
}

TEST_F(ExperimentFile, BadRowDataIsLocated) {
  EXPECT_EQ(errors_of(with_row_data("{ demos_per_task = 0 }")),
            "F:25:27: key 'demos_per_task' for variant 'no_vel' data must be >= 1");
  EXPECT_EQ(errors_of(with_row_data("{ demos = 40 }")), "F:25:10: unknown key 'demos' for variant 'no_vel' data");
  EXPECT_EQ(errors_of(with_row_data("40")),
            "F:25:8: variant 'no_vel': 'data' must be a table, e.g. data = { demos_per_task = 100 }");
  EXPECT_EQ(errors_of(with_row_data("{}")), "F:25:8: variant 'no_vel': 'data' sets nothing; give demos_per_task or "
                                            "held_out_demos_per_task, or leave it out");
}

TEST_F(ExperimentFile, ARowsOwnEvaluationIsReadCheckedAndAFactor) {
  const Experiment e =
      load_experiment(write(with_row_data("{ demos_per_task = 10 }\nevaluation = { temporal_ensemble = 0.05 }")),
                      registry_, false, {});
  EXPECT_EQ(e.variants[1].evaluation.temporal_ensemble, 0.05);
  EXPECT_FALSE(e.variants[0].evaluation.any());
  const auto rows = differences_from_reference(e);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].differences[0].key, "evaluation.temporal_ensemble");
  EXPECT_EQ(rows[0].differences[0].reference, "off");
  EXPECT_EQ(rows[0].differences[0].row, "0.05");
  EXPECT_EQ(errors_of(with_row_data("{ demos_per_task = 10 }\nevaluation = { temporal_ensemble = -1 }")),
            "F:26:36: key 'temporal_ensemble' for variant 'no_vel' evaluation must be >= 0");
  EXPECT_EQ(errors_of(with_row_data("{ demos_per_task = 10 }\nevaluation = {}")),
            "F:26:14: variant 'no_vel': 'evaluation' must be a table that sets something, e.g. evaluation = { "
            "temporal_ensemble = 0.01 }");
}

TEST_F(ExperimentFile, MissingVariantsAreReported) {
  const std::string text = std::string(kValid).substr(0, std::string(kValid).find("[[variant]]"));
  EXPECT_EQ(errors_of(text), "F:1:1: expected one or more [[variant]] tables");
}

}  // namespace
}  // namespace gambench::host
