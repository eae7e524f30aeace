#include "policy_core/speed_jitter.hpp"

#include <cmath>
#include <gtest/gtest.h>

namespace gambench::policy_core {
namespace {

// An L-shaped demonstration: 10 steps along x, then 10 along y, gripper closing midway.
std::vector<Action> l_path() {
  std::vector<Action> actions;
  for (int i = 0; i <= 20; ++i) {
    Action a;
    a.position = {0.01 * std::min(i, 10), 0.01 * std::max(i - 10, 0), 0.1};
    a.rotation = {0.0, 3.0, 0.02 * i};
    a.gripper = i < 10 ? 1.0 : -1.0;
    actions.push_back(a);
  }
  return actions;
}

double distance_to_path(const Action& a) {
  // The L path: segment (0,0)-(0.1,0) then (0.1,0)-(0.1,0.1), at z = 0.1.
  const double x = a.position[0], y = a.position[1];
  const double d1 = std::hypot(y, std::max({0.0, -x, x - 0.1}));
  const double d2 = std::hypot(x - 0.1, std::max({0.0, -y, y - 0.1}));
  return std::min(d1, d2) + std::abs(a.position[2] - 0.1);
}

TEST(SpeedJitter, AlphaOneIsTheIdentity) {
  const auto actions = l_path();
  const auto chunk = resample_chunk(actions, 3, 10, 1.0);
  ASSERT_EQ(chunk.size(), 10u);
  for (std::size_t k = 0; k < chunk.size(); ++k) {
    EXPECT_EQ(chunk[k].position, actions[3 + k].position);
    EXPECT_EQ(chunk[k].rotation, actions[3 + k].rotation);
    EXPECT_EQ(chunk[k].gripper, actions[3 + k].gripper);
  }
}

TEST(SpeedJitter, AnyAlphaStaysOnThePathAndKeepsItsOrder) {
  const auto actions = l_path();
  for (double alpha : {0.5, 0.77, 1.6, 2.7}) {
    const auto chunk = resample_chunk(actions, 2, 15, alpha);
    double previous_progress = -1;
    for (const auto& a : chunk) {
      EXPECT_LT(distance_to_path(a), 1e-12) << "alpha " << alpha;
      const double progress = a.position[0] + a.position[1];  // arc length along the L
      EXPECT_GE(progress, previous_progress - 1e-12) << "alpha " << alpha;
      previous_progress = progress;
    }
  }
}

TEST(SpeedJitter, FasterCoversMoreOfThePathAndHoldsTheLastAction) {
  const auto actions = l_path();
  const auto slow = resample_chunk(actions, 0, 10, 0.5);
  const auto fast = resample_chunk(actions, 0, 10, 2.0);
  EXPECT_NEAR(slow.back().position[0], 0.045, 1e-12);  // t = 4.5
  EXPECT_NEAR(fast.back().position[0], 0.1, 1e-12);    // t = 18: on the second leg
  EXPECT_NEAR(fast.back().position[1], 0.08, 1e-12);
  const auto beyond = resample_chunk(actions, 18, 10, 1.0);
  EXPECT_EQ(beyond.back().position, actions.back().position);
}

}  // namespace
}  // namespace gambench::policy_core
