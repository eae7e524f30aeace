// Behaviour modes read from crafted trajectories: the side of an obstacle a carried
// object passes, the grasp by the gripper's yaw on the object, and the order in which
// objects are taken; with the switches of a policy that does not commit.
#include <gtest/gtest.h>

#include <cmath>

#include "tabletop/modes.hpp"

namespace gambench::tabletop {
namespace {

using Eigen::Vector2d;

// A carry from (0.2, 0) past an obstacle at (0.3, 0) to (0.4, 0), `lateral` to the side
// (positive: left of the direction of travel) at the obstacle, linear in between.
SideLabeller carry(const std::vector<double>& laterals_at_steps) {
  SideLabeller labeller(Vector2d(0.2, 0), Vector2d(0.3, 0));
  const std::size_t n = laterals_at_steps.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double x = 0.2 + 0.2 * static_cast<double>(i) / static_cast<double>(n - 1);
    labeller.add(Vector2d(x, laterals_at_steps[i]));
  }
  return labeller;
}

TEST(SideLabeller, PassingOnTheLeftIsModeZeroAndOnTheRightModeOne) {
  const SideLabeller left = carry({0, 0.03, 0.06, 0.09, 0.09, 0.09, 0.06, 0.03, 0});
  EXPECT_EQ(left.mode(), 0);
  EXPECT_EQ(left.switches(), 0);
  const SideLabeller right = carry({0, -0.03, -0.06, -0.09, -0.09, -0.09, -0.06, -0.03, 0});
  EXPECT_EQ(right.mode(), 1);
  EXPECT_EQ(right.switches(), 0);
}

TEST(SideLabeller, TheSideIsRelativeToTheDirectionOfTravel) {
  // From (0.4, 0) back to (0.2, 0) with y > 0: that is the carrier's right.
  SideLabeller labeller(Vector2d(0.4, 0), Vector2d(0.3, 0));
  for (double x = 0.4; x >= 0.2 - 1e-9; x -= 0.025) labeller.add(Vector2d(x, 0.08));
  EXPECT_EQ(labeller.mode(), 1);
}

TEST(SideLabeller, ASwingFromOneSideToTheOtherBeforePassingIsASwitch) {
  // Heads left, then crosses to the right within the gate and passes on the right.
  SideLabeller labeller(Vector2d(0.2, 0), Vector2d(0.3, 0));
  for (const auto& p : {Vector2d(0.2, 0), Vector2d(0.25, 0.05), Vector2d(0.27, 0.06), Vector2d(0.28, -0.06),
                        Vector2d(0.31, -0.08), Vector2d(0.4, 0)}) {
    labeller.add(p);
  }
  EXPECT_EQ(labeller.mode(), 1);
  EXPECT_EQ(labeller.switches(), 1);
}

TEST(SideLabeller, NoModeUntilTheObjectPassesTheObstacle) {
  SideLabeller labeller(Vector2d(0.2, 0), Vector2d(0.3, 0));
  for (double x = 0.2; x < 0.28; x += 0.01) labeller.add(Vector2d(x, 0.05));
  EXPECT_EQ(labeller.mode(), -1);
}

TEST(GraspLabel, EachGraspIsTheNearestYawUpToTheSymmetry) {
  const std::vector<double> yaws = {0.0, M_PI / 2};
  EXPECT_EQ(grasp_label(0.1, yaws, M_PI), 0);
  EXPECT_EQ(grasp_label(M_PI / 2 - 0.2, yaws, M_PI), 1);
  EXPECT_EQ(grasp_label(M_PI - 0.1, yaws, M_PI), 0);       // the same grasp turned by pi
  EXPECT_EQ(grasp_label(-M_PI / 2 + 0.1, yaws, M_PI), 1);  // likewise
  EXPECT_EQ(grasp_label(M_PI / 2 + 0.3, yaws, 2 * M_PI), 1);
  EXPECT_EQ(grasp_label(M_PI - 0.1, yaws, 2 * M_PI), 1);  // without the symmetry, nearer pi/2 than 0
}

TEST(OrderLabeller, TheFirstObjectTakenIsTheModeAndTakingTheOtherFirstIsAnother) {
  OrderLabeller red_first;
  red_first.grasp(0, true);
  red_first.grasp(1, true);  // red was in the basket when blue was taken
  EXPECT_EQ(red_first.mode(), 0);
  EXPECT_EQ(red_first.switches(), 0);
  OrderLabeller blue_first;
  blue_first.grasp(1, true);
  blue_first.grasp(0, true);
  EXPECT_EQ(blue_first.mode(), 1);
  EXPECT_EQ(blue_first.switches(), 0);
}

TEST(OrderLabeller, LeavingAnObjectOutToTakeTheOtherIsASwitchButARegraspIsNot) {
  OrderLabeller labeller;
  labeller.grasp(0, true);
  labeller.grasp(0, false);  // dropped and taken again: the same object
  EXPECT_EQ(labeller.switches(), 0);
  labeller.grasp(1, false);  // red dropped outside the basket, blue taken
  EXPECT_EQ(labeller.mode(), 0);
  EXPECT_EQ(labeller.switches(), 1);
  EXPECT_EQ(labeller.holding(), 1);
}

TEST(LabelSequence, TheFirstLabelIsTheModeAndEachChangeASwitch) {
  LabelSequence labels;
  EXPECT_EQ(labels.first(), -1);
  for (int label : {1, 1, 0, 0, 1}) labels.add(label);
  EXPECT_EQ(labels.first(), 1);
  EXPECT_EQ(labels.changes(), 2);
}

}  // namespace
}  // namespace gambench::tabletop
