// Tables rebuilt from a results directory: pooled rates, the bold rule, paired
// McNemar, missing cells, and the files written.
#include "report/report.hpp"

#include <filesystem>
#include <fstream>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "report/recorded_episodes.hpp"
#include "report/statistics.hpp"
#include "../../support/expect_throws_message.hpp"

namespace gambench::host {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

namespace fs = std::filesystem;
using nlohmann::json;

// A cell whose first `solved` of `n` grid episodes on task "a" succeed.
json cell(const std::string& variant, int solved, int n) {
  json episodes = json::array();
  for (int i = 0; i < n; ++i) {
    episodes.push_back({{"task", "a"}, {"shift", "none"}, {"seed", 0}, {"index", i}, {"success", i < solved},
                        {"grasped", true}, {"success_strict", false}});
  }
  return {{"context", {{"git_commit", "x"}}},
          {"data", {{"cell", {{"variant", variant}}}, {"train", {{"train_wall_seconds", 2.0}}},
                    {"evaluation_seconds", 1.0}, {"episodes", episodes}}}};
}

class Report : public ::testing::Test {
 protected:
  void SetUp() override {
    // Per test: ctest may run the tests of this suite at once.
    dir_ = fs::temp_directory_path() / ("gambench_report_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "cells");
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const fs::path& name, const json& j) { std::ofstream(dir_ / name) << j.dump(); }
  json experiment(bool with_missing) {
    json cells = json::array({{{"variant", "ref"}, {"training_seed", 0}, {"cell_key", "k1"}, {"file", "cells/ref.json"}},
                              {{"variant", "weak"}, {"training_seed", 0}, {"cell_key", "k2"}, {"file", "cells/weak.json"}}});
    if (with_missing) {
      cells.push_back({{"variant", "weak"}, {"training_seed", 1}, {"cell_key", "k3"}, {"file", "cells/gone.json"}});
    }
    return {{"name", "t"}, {"title", "Test table"}, {"smoke", true}, {"tasks", {"a"}}, {"shifts", {"none"}},
            {"reference", "ref"}, {"observation", "state"}, {"training_seeds", {0}}, {"noise_seeds", {0}},
            {"demos_per_task", 3},
            {"rows", {{{"id", "ref"}, {"label", "Reference"}}, {{"id", "weak"}, {"label", "Weak"}}}},
            {"cells", cells}};
  }
  fs::path dir_;
};

TEST_F(Report, TheDemoCountSentenceNamesRowsThatSetTheirOwn) {
  json description = experiment(false);
  write("experiment.json", description);
  write("cells/ref.json", cell("ref", 20, 24));
  write("cells/weak.json", cell("weak", 2, 24));
  EXPECT_THAT(write_report(dir_, "test").markdown,
              AllOf(HasSubstr("trained on 3 expert demonstrations per task. "), Not(HasSubstr("its own count"))));
  description["rows"][0]["data"] = nullptr;  // as experiment.json writes a row without [data]
  description["rows"][1]["data"] = {{"demos_per_task", 3}};
  write("experiment.json", description);
  EXPECT_THAT(write_report(dir_, "test").markdown, Not(HasSubstr("its own count")));
  description["rows"][1]["data"] = {{"demos_per_task", 12}};
  write("experiment.json", description);
  EXPECT_THAT(write_report(dir_, "test").markdown,
              HasSubstr("trained on 3 expert demonstrations per task unless a row sets its own count, which its "
                        "label names. "));
}

TEST_F(Report, BoldsOnlyASeparatedBestAndPairsEpisodesForMcNemar) {
  write("experiment.json", experiment(false));
  write("cells/ref.json", cell("ref", 20, 24));
  write("cells/weak.json", cell("weak", 2, 24));
  const ReportSummary summary = write_report(dir_, "test");
  EXPECT_EQ(summary.cells_found, 2u);
  EXPECT_THAT(summary.markdown, HasSubstr("SMOKE RUN"));
  EXPECT_THAT(summary.markdown, HasSubstr("| Reference | **83.3 [64.1, 93.3] (24)** |")) << summary.markdown;
  EXPECT_THAT(summary.markdown, HasSubstr("| Weak | 8.3 [2.3, 25.8] (24) |")) << summary.markdown;
  // Discordant pairs: 18 solved by the reference only, none by the weak row only.
  char p[32];
  std::snprintf(p, sizeof(p), "%.1e", mcnemar_exact_p(0, 18));
  EXPECT_THAT(summary.markdown, HasSubstr(std::string(p) + " (0/18)")) << summary.markdown;
  for (const char* file : {"table.md", "table.csv", "episodes.jsonl.gz", "report.json"}) {
    EXPECT_TRUE(fs::exists(dir_ / file)) << file;
  }
  std::size_t episodes = 0;
  for_each_recorded_episode(dir_ / "episodes.jsonl.gz", [&](const RecordedEpisode&) { ++episodes; });
  EXPECT_EQ(episodes, 48u);  // both rows' 24 episodes, compressed
  std::ifstream csv(dir_ / "table.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "variant,label,task,shift,n,success,success_rate,success_low,success_high,grasp,grasp_rate,strict,"
            "mcnemar_reference,mcnemar_p,"
            "success_by_training_seed,bootstrap_low,bootstrap_high");
}

TEST_F(Report, OverlappingIntervalsAreNotBoldAndMissingCellsAreListed) {
  write("experiment.json", experiment(true));
  write("cells/ref.json", cell("ref", 12, 24));
  write("cells/weak.json", cell("weak", 10, 24));
  const ReportSummary summary = write_report(dir_, "test");
  EXPECT_EQ(summary.cells_found, 2u);
  EXPECT_EQ(summary.cells_expected, 3u);
  EXPECT_THAT(summary.markdown, Not(HasSubstr("**50.0"))) << summary.markdown;
  EXPECT_THAT(summary.markdown, HasSubstr("**Missing cells**"));
  EXPECT_THAT(summary.markdown, HasSubstr("weak/seed1"));
}

TEST_F(Report, NamesTheCommitsTheCellsWereComputedAt) {
  write("experiment.json", experiment(false));
  json ref = cell("ref", 12, 24), weak = cell("weak", 10, 24);
  ref["context"] = {{"git_commit", "1234567890abcdef"}, {"git_dirty", false}};
  weak["context"] = {{"git_commit", "fedcba0987654321"}, {"git_dirty", true}};
  write("cells/ref.json", ref);
  write("cells/weak.json", weak);
  const ReportSummary summary = write_report(dir_, "test");
  EXPECT_THAT(summary.markdown, HasSubstr("from 2/2 cells, computed at commit `1234567`, `fedcba0` (dirty).\n"))
      << summary.markdown;
}

// Seed 0 solves every episode and seed 1 none: the pooled Wilson interval is narrow
// around 50%, the seed bootstrap spans everything from 0 to 100.
TEST_F(Report, SeedTableGivesEachTrainingSeedAndABootstrapOverSeeds) {
  json e = experiment(false);
  e["training_seeds"] = {0, 1};
  e["cells"] = json::array({{{"variant", "ref"}, {"training_seed", 0}, {"cell_key", "k1"}, {"file", "cells/ref0.json"}},
                            {{"variant", "ref"}, {"training_seed", 1}, {"cell_key", "k2"}, {"file", "cells/ref1.json"}},
                            {{"variant", "weak"}, {"training_seed", 0}, {"cell_key", "k3"}, {"file", "cells/weak.json"}}});
  write("experiment.json", e);
  write("cells/ref0.json", cell("ref", 24, 24));
  write("cells/ref1.json", cell("ref", 0, 24));
  write("cells/weak.json", cell("weak", 6, 24));
  const ReportSummary summary = write_report(dir_, "test");
  EXPECT_THAT(summary.markdown, HasSubstr("| Reference | 50.0 [36.4, 63.6] (48) |")) << summary.markdown;
  EXPECT_THAT(summary.markdown, HasSubstr("| Reference | 100.0 / 0.0 [0.0, 100.0] | 100.0 / 0.0 [0.0, 100.0] |")) << summary.markdown;
  EXPECT_THAT(summary.markdown, HasSubstr("| Weak | 25.0 [")) << summary.markdown;
  std::ifstream in(dir_ / "report.json");
  const json report = json::parse(in);
  const json& seeds = report.at("data").at("counts").at(0).at("seeds");
  EXPECT_EQ(seeds.at("by_training_seed").size(), 2u);
  EXPECT_EQ(seeds.at("by_training_seed").at(1).at("success"), 0);
  EXPECT_DOUBLE_EQ(seeds.at("bootstrap").at("high").get<double>(), 1.0);
  // Each row over every column, as the Average column: what a sweep figure draws.
  const json& average = report.at("data").at("averages").at(1);
  EXPECT_EQ(average.at("variant"), "weak");
  EXPECT_EQ(average.at("n"), 24);
  EXPECT_EQ(average.at("success"), 6);
  EXPECT_LE(average.at("seeds").at("bootstrap").at("low").get<double>(), 0.25);
  EXPECT_GE(average.at("seeds").at("bootstrap").at("high").get<double>(), 0.25);
}

TEST_F(Report, ARowNamingItsOwnReferenceIsPairedWithThatRow) {
  // "both" differs from "weak" in one factor: its p-value is against "weak", not "ref".
  json e = experiment(false);
  e["rows"] = {{{"id", "ref"}, {"label", "Reference"}, {"reference", ""}},
               {{"id", "weak"}, {"label", "Weak"}, {"reference", "ref"}},
               {{"id", "both"}, {"label", "Weak, twice"}, {"reference", "weak"}}};
  e["cells"].push_back({{"variant", "both"}, {"training_seed", 0}, {"cell_key", "k3"}, {"file", "cells/both.json"}});
  write("experiment.json", e);
  write("cells/ref.json", cell("ref", 20, 24));
  write("cells/weak.json", cell("weak", 2, 24));
  write("cells/both.json", cell("both", 5, 24));
  const ReportSummary summary = write_report(dir_, "test");
  char p[32];
  std::snprintf(p, sizeof(p), "%.1e", mcnemar_exact_p(0, 18));
  EXPECT_THAT(summary.markdown, HasSubstr("| Weak | Reference | " + std::string(p) + " (0/18) |"))
      << summary.markdown;
  std::snprintf(p, sizeof(p), "%.3f", mcnemar_exact_p(3, 0));
  EXPECT_THAT(summary.markdown, HasSubstr("| Weak, twice | Weak | " + std::string(p) + " (3/0) |"))
      << summary.markdown;
  std::ifstream in(dir_ / "report.json");
  const json report = json::parse(in);
  EXPECT_EQ(report.at("data").at("counts").at(2).at("mcnemar").at("reference"), "weak");
  EXPECT_TRUE(report.at("data").at("counts").at(0).at("mcnemar").is_null());
}

TEST_F(Report, HeldOutMetricsAreTheMeanOverARowsCellsInCentimetres) {
  json e = experiment(false);
  e["cells"].push_back({{"variant", "ref"}, {"training_seed", 1}, {"cell_key", "k3"}, {"file", "cells/ref1.json"}});
  write("experiment.json", e);
  json ref0 = cell("ref", 12, 24), ref1 = cell("ref", 12, 24);
  ref0["data"]["train"]["metrics"] = {{"heldout_position_error", 0.030}, {"heldout_token_accuracy", 0.1},
                                      {"heldout_object_position_error", 0.02}};
  ref1["data"]["train"]["metrics"] = {{"heldout_position_error", 0.050}, {"heldout_token_accuracy", 0.2}};
  write("cells/ref.json", ref0);
  write("cells/ref1.json", ref1);
  write("cells/weak.json", cell("weak", 10, 24));
  const ReportSummary summary = write_report(dir_, "test");
  EXPECT_THAT(summary.markdown, HasSubstr("## Held-out demos")) << summary.markdown;
  // 3 and 5 cm, 0.1 and 0.2; the probe's error is one cell's; the weak row has none.
  EXPECT_THAT(summary.markdown, HasSubstr("| Reference | 2 | 4.0 | 0.150 | - | 2.0 |")) << summary.markdown;
  EXPECT_THAT(summary.markdown, Not(HasSubstr("| Weak | 1 | -"))) << summary.markdown;
}

TEST_F(Report, WithoutHeldOutMetricsThereIsNoHeldOutSection) {
  write("experiment.json", experiment(false));
  write("cells/ref.json", cell("ref", 12, 24));
  write("cells/weak.json", cell("weak", 10, 24));
  EXPECT_THAT(write_report(dir_, "test").markdown, Not(HasSubstr("Held-out")));
}

// A cell of an experiment with suites: task "a" all solved (or none), task "b" the
// opposite.
json suite_cell(const std::string& variant, const std::vector<std::string>& tasks, bool first_solved) {
  json c = cell(variant, 0, 0);
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    for (int i = 0; i < 24; ++i) {
      c["data"]["episodes"].push_back({{"task", tasks[t]}, {"shift", "none"}, {"seed", 0}, {"index", i},
                                       {"success", (t == 0) == first_solved}, {"grasped", true},
                                       {"success_strict", false}});
    }
  }
  return c;
}

// Two suites: columns are suites, each pooling its tasks, while McNemar pairs the
// same grid index of each task separately (one task's episode is not another's).
TEST_F(Report, SuiteColumnsPoolTheirTasksAndPairEachTasksEpisodes) {
  json e = experiment(false);
  e["tasks"] = {"a", "b", "c"};
  e["suites"] = {{{"id", "one"}, {"label", "One"}, {"tasks", {"a", "b"}}}, {{"id", "two"}, {"label", "Two"}, {"tasks", {"c"}}}};
  e["rows"] = {{{"id", "ref"}, {"label", "Reference"}, {"paper", {90.0, 80.0}}}, {{"id", "weak"}, {"label", "Weak"}}};
  e["cells"] = json::array();
  for (const std::string variant : {"ref", "weak"}) {
    for (const std::string suite : {"one", "two"}) {
      e["cells"].push_back({{"variant", variant}, {"suite", suite}, {"training_seed", 0}, {"cell_key", "k"},
                            {"file", "cells/" + variant + "-" + suite + ".json"}});
    }
  }
  write("experiment.json", e);
  write("cells/ref-one.json", suite_cell("ref", {"a", "b"}, true));
  write("cells/weak-one.json", suite_cell("weak", {"a", "b"}, false));
  write("cells/ref-two.json", suite_cell("ref", {"c"}, true));
  write("cells/weak-two.json", suite_cell("weak", {"c"}, false));
  const ReportSummary summary = write_report(dir_, "test");
  EXPECT_THAT(summary.markdown, HasSubstr("| Variant | One | Two | Average |")) << summary.markdown;
  EXPECT_THAT(summary.markdown, HasSubstr("| Reference | 50.0 [36.4, 63.6] (48) | **100.0 [86.2, 100.0] (24)** |")) << summary.markdown;
  char p[32];
  std::snprintf(p, sizeof(p), "%.3f", mcnemar_exact_p(24, 24));
  EXPECT_THAT(summary.markdown, HasSubstr("| Weak | Reference | " + std::string(p) + " (24/24) |"))
      << summary.markdown;
  EXPECT_THAT(summary.markdown, HasSubstr("## Against the paper")) << summary.markdown;
  EXPECT_THAT(summary.markdown, HasSubstr("| Reference | 50.0 / 90.0 | 100.0 / 80.0 | 66.7 / 85.0 |"))
      << summary.markdown;
  std::ifstream in(dir_ / "report.json");
  EXPECT_EQ(json::parse(in).at("data").at("cells").at(0).at("cell"), "ref/one/seed0");
}

TEST_F(Report, MissingExperimentFileIsNamed) {
  GAMBENCH_EXPECT_THROWS_MESSAGE(write_report(dir_, "test"), std::runtime_error,
                                 ::testing::StrEq((dir_ / "experiment.json").string() + ": cannot be read"));
}

}  // namespace
}  // namespace gambench::host
