// The ETA of a training stage counts only the steps timed since its first report.
#include <gtest/gtest.h>

#include "evaluation/training_run.hpp"

namespace gambench::host {
namespace {

TEST(TrainingProgress, RemainingTimeUsesTheStepsSinceTheFirstReport) {
  // First report at step 25, 10 s later at step 125: 100 steps per 10 s, 875 to go.
  EXPECT_DOUBLE_EQ(remaining_seconds(10.0, 25, 125, 1000), 87.5);
  EXPECT_DOUBLE_EQ(remaining_seconds(10.0, 25, 1000, 1000), 0.0);
}

TEST(TrainingProgress, NoEstimateBeforeASecondReport) {
  // At the first report nothing has been timed: an estimate of 0 s would be a lie.
  EXPECT_LT(remaining_seconds(0.0, 25, 25, 10000), 0.0);
  EXPECT_LT(remaining_seconds(3.0, 0, 0, 10000), 0.0);
}

}  // namespace
}  // namespace gambench::host
