// The expert's choice among grasps that are the same up to the gripper's (or the
// object's) symmetry: the one nearest the gripper's heading.
#include <cmath>
#include <gtest/gtest.h>
#include <stdexcept>

#include "tabletop/tabletop_task.hpp"

namespace gambench::tabletop {
namespace {

double angular_distance(double a, double b) { return std::abs(std::atan2(std::sin(a - b), std::cos(a - b))); }

TEST(NearestEquivalentYaw, IsAnEquivalentYawAndNoOtherIsNearer) {
  for (double period : {M_PI, M_PI / 2}) {
    for (double yaw = -3.1; yaw < 3.2; yaw += 0.37) {
      for (double reference = -3.1; reference < 3.2; reference += 0.41) {
        const double chosen = nearest_equivalent_yaw(yaw, period, reference);
        EXPECT_GT(chosen, -M_PI - 1e-12);
        EXPECT_LE(chosen, M_PI + 1e-12);
        const double turns = std::remainder(chosen - yaw, period);
        EXPECT_NEAR(turns, 0.0, 1e-9) << "not yaw + k * period";
        EXPECT_LE(angular_distance(chosen, reference), period / 2 + 1e-9);
        for (int k = -4; k <= 4; ++k) {
          EXPECT_LE(angular_distance(chosen, reference), angular_distance(yaw + k * period, reference) + 1e-9);
        }
      }
    }
  }
}

TEST(NearestEquivalentYaw, ACarrotAtYawPiIsGraspedWithoutAHalfTurn) {
  EXPECT_NEAR(nearest_equivalent_yaw(M_PI, M_PI, 0.0), 0.0, 1e-12);
  EXPECT_NEAR(nearest_equivalent_yaw(-M_PI / 2, M_PI, -0.2), -M_PI / 2, 1e-12);
  EXPECT_NEAR(nearest_equivalent_yaw(-M_PI / 2, M_PI, 0.2), M_PI / 2, 1e-12);
  EXPECT_NEAR(nearest_equivalent_yaw(M_PI / 2, M_PI / 2, 0.1), 0.0, 1e-12);
}

TEST(NearestEquivalentYaw, RefusesANonPositivePeriod) {
  EXPECT_THROW(nearest_equivalent_yaw(0.0, 0.0, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace gambench::tabletop
