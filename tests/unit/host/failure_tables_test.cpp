// Where failures were lost: episodes counted by the furthest phase they reached and by
// their failure reason.
#include "report/failure_tables.hpp"

#include <gtest/gtest.h>

namespace gambench::host {
namespace {

nlohmann::json episode(bool success, double phase, const std::string& reason, const std::string& error = "") {
  return {{"success", success}, {"failure_reason", reason}, {"error", error},
          {"diagnostics", {{"phase_reached", phase}, {"gap", 0.01}}}};
}

RowFailures crafted() {
  RowFailures row;
  row.label = "Row";
  add_failure_episode(episode(true, 4, ""), row);
  add_failure_episode(episode(false, 0, "not above target"), row);
  add_failure_episode(episode(false, 0, "not above target"), row);
  add_failure_episode(episode(false, 2, "not above target"), row);
  add_failure_episode(episode(false, 4, "below target"), row);
  add_failure_episode(episode(false, 0, "", "policy.act(): boom"), row);
  return row;
}

TEST(FailureTables, FailuresAreCountedByTheFurthestPhaseAndTheirReason) {
  const RowFailures row = crafted();
  EXPECT_EQ(row.recorded, 6);
  EXPECT_EQ(row.failed(), 5);
  EXPECT_EQ(row.failed_at, (std::array<std::int64_t, kPhases>{3, 0, 1, 0, 1}));
  EXPECT_EQ(row.reasons.at("not above target"), 3);
  EXPECT_EQ(row.reasons.at("plugin error"), 1);  // an error is named as such, not by the task's reason
}

TEST(FailureTables, AnEpisodeWithoutAPhaseRecordIsLeftOut) {
  RowFailures row;
  EXPECT_FALSE(add_failure_episode({{"success", false}, {"diagnostics", {{"gap", 0.0}}}}, row));
  EXPECT_FALSE(add_failure_episode({{"success", false}}, row));
  EXPECT_EQ(row.recorded, 0);
  EXPECT_TRUE(failure_phase_table({row}).rows.empty());
}

TEST(FailureTables, TablesGiveCountsWithTheirShareOfTheRowsFailures) {
  const TextTable phases = failure_phase_table({crafted()});
  ASSERT_EQ(phases.rows.size(), 1u);
  EXPECT_EQ(phases.header.at(2), "never grasped");
  EXPECT_EQ(phases.rows[0].at(1), "5 of 6");
  EXPECT_EQ(phases.rows[0].at(2), "3 (60.0%)");
  EXPECT_EQ(phases.rows[0].at(3), "0 (0.0%)");
  const TextTable reasons = failure_reason_table({crafted()}, 1);
  EXPECT_EQ(reasons.header, (std::vector<std::string>{"Variant", "failed", "not above target", "other reasons"}));
  EXPECT_EQ(reasons.rows[0].at(2), "3 (60.0%)");
  EXPECT_EQ(reasons.rows[0].at(3), "2 (40.0%)");
}

}  // namespace
}  // namespace gambench::host
