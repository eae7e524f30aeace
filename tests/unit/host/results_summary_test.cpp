// The results summary: claims judged from fabricated experiments with known outcomes.
#include "report/results_summary.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include "../../support/expect_throws_message.hpp"
#include "report/statistics.hpp"

namespace gambench::host {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

namespace fs = std::filesystem;
using nlohmann::json;

class ResultsSummaryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("gambench_summary_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // An experiment with rows "strong" (solves the first `strong` of 24 configurations
  // at every seed) and "weak" (the first `weak`), 2 training seeds x 2 noise seeds.
  void write_experiment(const std::string& name, int strong, int weak, bool dirty) {
    const fs::path dir = root_ / name;
    fs::create_directories(dir);
    json claims = json::array({{{"text", "strong beats weak"}, {"better", "strong"}, {"worse", "weak"}}});
    json description = {{"name", name},
                         {"title", "Table " + name},
                         {"question", "Does strong beat weak?"},
                         {"claims", claims},
                         {"smoke", false},
                         {"training_seeds", {0, 1}},
                         {"noise_seeds", {0, 1}},
                         {"demos_per_task", 50},
                         {"rows", {{{"id", "strong"}, {"label", "Strong"}}, {{"id", "weak"}, {"label", "Weak"}}}},
                         {"cells", json::array({1, 2, 3, 4})}};
    std::ofstream(dir / "experiment.json") << description.dump();
    std::ofstream episodes(dir / "episodes.jsonl");
    for (const auto& [variant, solved] : {std::pair<std::string, int>{"strong", strong}, {"weak", weak}}) {
      for (int seed = 0; seed < 2; ++seed) {
        for (int noise = 0; noise < 2; ++noise) {
          for (int index = 0; index < 24; ++index) {
            episodes << json{{"variant", variant}, {"training_seed", seed}, {"task", "a"}, {"shift", "none"},
                             {"seed", noise}, {"index", index}, {"success", index < solved}}.dump()
                     << "\n";
          }
        }
      }
    }
    json cells = json::array();
    for (int i = 0; i < 4; ++i) cells.push_back({{"context", {{"git_commit", "abcdef0123"}, {"git_dirty", dirty}}}});
    std::ofstream(dir / "report.json") << json{{"data", {{"cells", cells}}}}.dump();
  }
  fs::path root_;
};

TEST_F(ResultsSummaryTest, TheSizeSaysWhenARowSetsItsOwnDemoCount) {
  write_experiment("shared_count", 20, 4, false);
  write_experiment("own_count", 20, 4, false);
  json description = json::parse(std::ifstream(root_ / "own_count" / "experiment.json"));
  description["rows"][1]["data"] = {{"demos_per_task", 200}};
  std::ofstream(root_ / "own_count" / "experiment.json") << description.dump();
  const std::string md = write_results_summary(root_, "x", [](const fs::path&) { return "current"; }).markdown;
  const std::size_t own = md.find("## own_count"), shared = md.find("## shared_count");
  ASSERT_NE(own, std::string::npos);
  ASSERT_NE(shared, std::string::npos);
  EXPECT_THAT(md.substr(own, shared - own), HasSubstr("50 demonstrations per task unless a row sets its own count, "));
  EXPECT_THAT(md.substr(shared), AllOf(HasSubstr("50 demonstrations per task, "), Not(HasSubstr("its own count"))));
}

TEST_F(ResultsSummaryTest, VerdictNeedsSignificanceAndADirection) {
  EXPECT_EQ(claim_verdict(0.6, 0.4, 0.01), ClaimVerdict::agrees);
  EXPECT_EQ(claim_verdict(0.4, 0.6, 0.01), ClaimVerdict::contradicts);
  EXPECT_EQ(claim_verdict(0.6, 0.4, 0.2), ClaimVerdict::unresolved);
  EXPECT_EQ(claim_verdict(0.5, 0.5, 0.0), ClaimVerdict::unresolved);
}

TEST_F(ResultsSummaryTest, EachExperimentsClaimIsJudgedFromItsEpisodes) {
  write_experiment("agreeing", 20, 4, false);      // 16 configurations x 4 episodes for strong only
  write_experiment("contradicting", 4, 20, true);  // the other way round
  write_experiment("tied", 12, 12, false);
  fs::create_directories(root_ / "not_an_experiment");
  const ResultsSummary summary = write_results_summary(
      root_, "gambench report --summary R", [](const fs::path& folder) { return "status of " + folder.filename().string(); });
  EXPECT_EQ(summary.experiments, 3);
  const std::string& md = summary.markdown;
  EXPECT_TRUE(fs::exists(root_ / "README.md"));
  EXPECT_THAT(md, HasSubstr("## agreeing: Table agreeing")) << md;
  EXPECT_THAT(md, HasSubstr("**Question.** Does strong beat weak?")) << md;
  EXPECT_THAT(md, HasSubstr("| strong beats weak | Strong: 83.3 [")) << md;
  EXPECT_THAT(md, HasSubstr("(64/0) | agrees |")) << md;
  EXPECT_THAT(md, HasSubstr("(0/64) | contradicts |")) << md;
  EXPECT_THAT(md, HasSubstr("(0/0) | not resolved (p >= 0.05) |")) << md;
  EXPECT_THAT(md, HasSubstr("from commit abcdef0 (dirty: not a publishable result)")) << md;
  EXPECT_THAT(md, HasSubstr("| [agreeing](agreeing/table.md) | Does strong beat weak? | 2 training seeds x 2 noise seeds, "
                    "up to 96 episodes per row | 1 agree, 0 contradict, 0 not resolved | status of agreeing |"))
      << md;
  EXPECT_THAT(md, HasSubstr("**Status.** status of tied.")) << md;
  EXPECT_THAT(md, Not(HasSubstr("not_an_experiment")));
  // Sorted by folder name.
  EXPECT_LT(md.find("## agreeing"), md.find("## contradicting"));
  EXPECT_LT(md.find("## contradicting"), md.find("## tied"));
}

// Strong solves suite one's task and none of suite two's, weak the opposite: a claim on
// one suite is judged on its episodes only; pooled, the two rows tie.
TEST_F(ResultsSummaryTest, AClaimOnASuiteIsJudgedOnThatSuitesEpisodes) {
  const fs::path dir = root_ / "suites";
  fs::create_directories(dir);
  json claims = json::array({{{"text", "strong wins on one"}, {"better", "strong"}, {"worse", "weak"}, {"suite", "one"}},
                             {{"text", "strong wins on two"}, {"better", "strong"}, {"worse", "weak"}, {"suite", "two"}},
                             {{"text", "strong wins"}, {"better", "strong"}, {"worse", "weak"}}});
  json description = {{"name", "suites"}, {"claims", claims}, {"smoke", false}, {"training_seeds", {0}},
                      {"noise_seeds", {0}}, {"demos_per_task", 50},
                      {"suites", {{{"id", "one"}, {"tasks", {"a"}}}, {{"id", "two"}, {"tasks", {"b"}}}}},
                      {"rows", {{{"id", "strong"}}, {{"id", "weak"}}}}, {"cells", json::array()}};
  std::ofstream(dir / "experiment.json") << description.dump();
  std::ofstream episodes(dir / "episodes.jsonl");
  for (const std::string variant : {"strong", "weak"}) {
    for (const std::string task : {"a", "b"}) {
      for (int index = 0; index < 24; ++index) {
        episodes << json{{"variant", variant}, {"training_seed", 0}, {"task", task}, {"shift", "none"}, {"seed", 0},
                         {"index", index}, {"success", (variant == "strong") == (task == "a")}}.dump()
                 << "\n";
      }
    }
  }
  episodes.close();
  const std::string md =
      write_results_summary(root_, "x", [](const fs::path&) { return "current"; }).markdown;
  EXPECT_THAT(md, HasSubstr("| strong wins on one | strong: 100.0 [100.0, 100.0] | weak: 0.0 [0.0, 0.0] |"))
      << md;
  EXPECT_THAT(md, HasSubstr("(24/0) | agrees |")) << md;
  EXPECT_THAT(md, HasSubstr("(0/24) | contradicts |")) << md;
  EXPECT_THAT(md, HasSubstr("(24/24) | not resolved (p >= 0.05) |")) << md;
}

// Over 48 configurations the baseline leads by 40 at "50" (48 against 8) and by 4 at
// "200" (48 against 44): the lead shrinks on 36 configurations and grows on none. The
// reversed claim contradicts; a row with no episodes is not measured.
TEST_F(ResultsSummaryTest, AGapClaimComparesTwoLeadsByTheSignTest) {
  const fs::path dir = root_ / "gaps";
  fs::create_directories(dir);
  const json shrinks = {{"text", "the lead shrinks"}, {"better", "base_50"}, {"worse", "gam_50"},
                        {"gap_shrinks_to", {"base_200", "gam_200"}}};
  json reversed = {{"text", "the lead grows"}, {"better", "base_200"}, {"worse", "gam_200"},
                   {"gap_shrinks_to", {"base_50", "gam_50"}}};
  json absent = shrinks;
  absent["text"] = "missing row";
  absent["gap_shrinks_to"] = {"base_200", "gam_400"};
  json description = {{"name", "gaps"}, {"claims", {shrinks, reversed, absent}}, {"smoke", false},
                      {"training_seeds", {0, 1}}, {"noise_seeds", {0}}, {"demos_per_task", 50},
                      {"rows", {{{"id", "base_50"}}, {{"id", "gam_50"}}, {{"id", "base_200"}}, {{"id", "gam_200"}}}},
                      {"cells", json::array()}};
  std::ofstream(dir / "experiment.json") << description.dump();
  std::ofstream episodes(dir / "episodes.jsonl");
  for (const auto& [variant, solved] : std::map<std::string, int>{{"base_50", 24}, {"gam_50", 4}, {"base_200", 24}, {"gam_200", 22}}) {
    for (int seed = 0; seed < 2; ++seed) {
      for (int index = 0; index < 24; ++index) {
        episodes << json{{"variant", variant}, {"training_seed", seed}, {"task", "a"}, {"shift", "none"}, {"seed", 0},
                         {"index", index}, {"success", index < solved}}.dump()
                 << "\n";
      }
    }
  }
  episodes.close();
  const std::string md = write_results_summary(root_, "x", [](const fs::path&) { return "current"; }).markdown;
  char p[32];
  std::snprintf(p, sizeof(p), "%.1e", mcnemar_exact_p(36, 0));
  EXPECT_THAT(md, HasSubstr("| the lead shrinks | base_50 - gam_50: 83.3 points | base_200 - gam_200: 8.3 points (48 "
                            "configurations all four ran) | " + std::string(p) + " (sign test, 36/0) | agrees |"))
      << md;
  EXPECT_THAT(md, HasSubstr("(sign test, 0/36) | contradicts |")) << md;
  EXPECT_THAT(md, HasSubstr("| missing row | base_50 - gam_50 | base_200 - gam_400 | no episodes of gam_400 | not "
                            "measured |"))
      << md;
}

TEST_F(ResultsSummaryTest, AFolderWithoutExperimentsIsAnErrorNamingIt) {
  GAMBENCH_EXPECT_THROWS_MESSAGE(write_results_summary(root_, "x", [](const fs::path&) { return "current"; }),
                                 std::runtime_error, HasSubstr(root_.string() + ": no experiment results in it"));
  EXPECT_FALSE(fs::exists(root_ / "README.md"));
}

TEST_F(ResultsSummaryTest, AMalformedEpisodeLineIsNamedWithItsLine) {
  write_experiment("broken", 10, 5, false);
  std::ofstream(root_ / "broken" / "episodes.jsonl", std::ios::app) << "{not json\n";
  GAMBENCH_EXPECT_THROWS_MESSAGE(write_results_summary(root_, "x", [](const fs::path&) { return "current"; }),
                                 std::runtime_error, HasSubstr("episodes.jsonl:193: not an episode record"));
}

}  // namespace
}  // namespace gambench::host
