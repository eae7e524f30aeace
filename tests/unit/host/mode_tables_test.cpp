// The behaviour-mode tables from episode records: the entropy of the successful
// episodes' modes, failures left out, and the share of episodes that switched.
#include <gtest/gtest.h>

#include "report/mode_tables.hpp"

namespace gambench::host {
namespace {

nlohmann::json episode(int index, bool success, int mode, int switches = 0) {
  return {{"index", index},
          {"success", success},
          {"diagnostics", {{"mode", mode}, {"mode_switches", switches}, {"modes", 2}}}};
}

TEST(ModeTables, SuccessesInBothModesEquallyHaveEntropyOneAndFailuresDoNotCount) {
  RowModes row;
  for (int i = 0; i < 24; ++i) {
    ASSERT_TRUE(add_mode_episode(episode(i, true, i % 2), 0, 0, 0, row));
    ASSERT_TRUE(add_mode_episode(episode(i, false, 0), 0, 0, 0, row));  // failures in one mode: not counted
  }
  const ModeEntropy e = mode_entropy(row, {0});
  ASSERT_TRUE(e.value.has_value());
  EXPECT_NEAR(*e.value, 1.0, 1e-12);
  EXPECT_EQ(e.successes, 24);
}

TEST(ModeTables, SuccessesInOneModeHaveEntropyZero) {
  RowModes row;
  for (int i = 0; i < 24; ++i) add_mode_episode(episode(i, true, 1), 0, 0, 0, row);
  const ModeEntropy e = mode_entropy(row, {0});
  EXPECT_DOUBLE_EQ(*e.value, 0.0);
  EXPECT_DOUBLE_EQ(e.interval->high, 0.0);
}

TEST(ModeTables, NoSuccessLeavesTheEntropyUndefinedAndSwitchesAreCountedOverEveryEpisode) {
  RowModes row;
  for (int i = 0; i < 4; ++i) add_mode_episode(episode(i, false, 0, i == 0 ? 1 : 0), 0, 0, 0, row);
  EXPECT_FALSE(mode_entropy(row, {0}).value.has_value());
  const TextTable switches = mode_switch_table({row}, {"avoid"});
  EXPECT_EQ(switches.rows.at(0).at(1).rfind("25.0", 0), 0u) << switches.rows[0][1];
}

TEST(ModeTables, AnEpisodeWithoutModeDiagnosticsIsNotAdded) {
  RowModes row;
  EXPECT_FALSE(add_mode_episode({{"index", 0}, {"success", true}, {"diagnostics", nlohmann::json::object()}}, 0, 0, 0, row));
  EXPECT_TRUE(row.outcomes.empty());
}

}  // namespace
}  // namespace gambench::host
