// The row comparison: paired counts from fabricated episodes with known outcomes, and
// located errors for bad rows and files.
#include "report/row_comparison.hpp"

#include <filesystem>
#include <fstream>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../../support/expect_throws_message.hpp"
#include "report/statistics.hpp"

namespace gambench::host {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

namespace fs = std::filesystem;
using nlohmann::json;

class RowComparisonTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("gambench_compare_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    json rows = json::array({{{"id", "a"}, {"label", "Row A"}}, {{"id", "b"}, {"label", "Row B"}},
                             {{"id", "c"}, {"label", "Row C"}}});
    std::ofstream(dir_ / "experiment.json") << json{{"name", "t"}, {"rows", rows}}.dump();
  }
  void TearDown() override { fs::remove_all(dir_); }

  void episode(const std::string& variant, int seed, const std::string& task, int index, bool success) {
    std::ofstream(dir_ / "episodes.jsonl", std::ios::app)
        << json{{"variant", variant}, {"training_seed", seed}, {"task", task}, {"shift", "none"},
                {"seed", 0},          {"index", index},        {"success", success}}
               .dump()
        << "\n";
  }
  fs::path dir_;
};

TEST_F(RowComparisonTest, CountsEachTaskAndSeedFromThePairedEpisodesOnly) {
  // Task x: a solves 0-5, b solves 3-9 of 12 configurations, at seeds 0 and 1.
  for (int seed = 0; seed < 2; ++seed) {
    for (int i = 0; i < 12; ++i) {
      episode("a", seed, "x", i, i < 6);
      episode("b", seed, "x", i, i >= 3 && i < 10);
    }
  }
  // Task w at seed 0 only, written after x but listed first (by name): a solves all 4, b none.
  for (int i = 0; i < 4; ++i) episode("a", 0, "w", i, true), episode("b", 0, "w", i, false);
  episode("a", 1, "w", 0, true);  // no pair in b: left out
  episode("c", 0, "x", 0, true);  // another row: ignored

  const RowComparison c = compare_recorded_rows(dir_, "a", "b");
  EXPECT_EQ(c.first_label, "Row A");
  ASSERT_EQ(c.by_task.size(), 2u);
  EXPECT_EQ(c.by_task[0].first, "w");
  EXPECT_EQ(c.by_task[1].first, "x");
  const PairedCounts& x = c.by_task[1].second;
  EXPECT_EQ(x.pairs, 24);
  EXPECT_EQ(x.first_solved, 12);
  EXPECT_EQ(x.second_solved, 14);
  EXPECT_EQ(x.only_first, 6);   // 0-2 at each seed
  EXPECT_EQ(x.only_second, 8);  // 6-9 at each seed
  EXPECT_DOUBLE_EQ(x.mcnemar_p(), mcnemar_exact_p(6, 8));
  const PairedCounts& w = c.by_task[0].second;
  EXPECT_EQ(w.pairs, 4);
  EXPECT_EQ(w.only_first, 4);
  EXPECT_EQ(c.all.pairs, 28);
  EXPECT_EQ(c.all.only_first, 10);
  EXPECT_EQ(c.all.only_second, 8);
  ASSERT_EQ(c.by_training_seed.size(), 2u);
  EXPECT_EQ(c.by_training_seed[0].first, 0);
  EXPECT_EQ(c.by_training_seed[0].second.pairs, 16);
  EXPECT_EQ(c.by_training_seed[1].second.pairs, 12);
}

TEST_F(RowComparisonTest, SwappingTheRowsSwapsTheirCountsAndKeepsP) {
  for (int i = 0; i < 10; ++i) episode("a", 0, "x", i, i < 7), episode("b", 0, "x", i, i % 2 == 0);
  const RowComparison ab = compare_recorded_rows(dir_, "a", "b");
  const RowComparison ba = compare_recorded_rows(dir_, "b", "a");
  EXPECT_EQ(ab.all.only_first, ba.all.only_second);
  EXPECT_EQ(ab.all.first_solved, ba.all.second_solved);
  EXPECT_DOUBLE_EQ(ab.all.mcnemar_p(), ba.all.mcnemar_p());
}

TEST_F(RowComparisonTest, RendersBothRatesAndTheDiscordantPairs) {
  for (int i = 0; i < 4; ++i) episode("a", 0, "x", i, true), episode("b", 0, "x", i, i == 0);
  const std::string text = render_row_comparison(compare_recorded_rows(dir_, "a", "b"), "results/t");
  EXPECT_THAT(text, AllOf(HasSubstr("# results/t: a against b"), HasSubstr("a: Row A. b: Row B."),
                          HasSubstr("| x | 4 | 4 (100.0%) | 1 (25.0%) | 3 | 0 | 0.250 |"),
                          HasSubstr("| all tasks | 4 |"), HasSubstr("| training seed |")));
}

TEST_F(RowComparisonTest, BadRowsAreNamedWithTheRowsTheTableHas) {
  episode("a", 0, "x", 0, true);
  GAMBENCH_EXPECT_THROWS_MESSAGE(compare_recorded_rows(dir_, "a", "gam"), std::invalid_argument,
                                 AllOf(HasSubstr(dir_.string()), HasSubstr("no row 'gam'"), HasSubstr("a, b, c")));
  GAMBENCH_EXPECT_THROWS_MESSAGE(compare_recorded_rows(dir_, "a", "a"), std::invalid_argument,
                                 HasSubstr("with itself"));
  GAMBENCH_EXPECT_THROWS_MESSAGE(compare_recorded_rows(dir_, "a", "b"), std::invalid_argument,
                                 AllOf(HasSubstr("'b' (0 episodes)"), HasSubstr("no recorded episode in common")));
}

TEST_F(RowComparisonTest, AMalformedLineIsNamedByFileAndLine) {
  episode("a", 0, "x", 0, true);
  std::ofstream(dir_ / "episodes.jsonl", std::ios::app) << "{\"variant\": \"b\", \"success\": true}\n";
  GAMBENCH_EXPECT_THROWS_MESSAGE(compare_recorded_rows(dir_, "a", "b"), std::runtime_error,
                                 HasSubstr("episodes.jsonl:2: not an episode record"));
  fs::remove(dir_ / "episodes.jsonl");
  GAMBENCH_EXPECT_THROWS_MESSAGE(compare_recorded_rows(dir_, "a", "b"), std::runtime_error,
                                 HasSubstr("episodes.jsonl.gz: cannot be read"));
}

}  // namespace
}  // namespace gambench::host
