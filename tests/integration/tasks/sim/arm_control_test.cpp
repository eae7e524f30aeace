#include <gtest/gtest.h>
#include <random>

#include "arm_scene.hpp"
#include "../../../support/expect_throws_message.hpp"

namespace gambench::sim {
namespace {

using test::ArmScene;

double angle_between(const Mat3d& a, const Mat3d& b) { return rotation_vector(a * b.transpose()).norm(); }

TEST(ArmControl, ReachesRandomReachableTargetsWithin5mmAnd3Degrees) {
  ArmScene scene(false);
  const KinematicChain& chain = scene.controller->chain();
  std::mt19937 rng(4);
  int reached = 0;
  const int trials = 12;
  for (int trial = 0; trial < trials; ++trial) {
    // Reachable by construction: FK of a configuration with the tool above the table.
    VectorXd goal(6);
    Transform target;
    do {
      for (int i = 0; i < 6; ++i) {
        std::uniform_real_distribution<double> u(std::max(chain.lower()[i], -1.5) + 0.2, std::min(chain.upper()[i], 1.5) - 0.2);
        goal[i] = u(rng);
      }
      target = chain.forward(goal);
    } while (target.translation().z() < 0.08 || target.translation().head<2>().norm() < 0.15);
    for (int period = 0; period < 15; ++period) scene.move(target.translation(), target.linear(), 1.0);
    const Transform tool = scene.controller->tool_pose();
    const double position_error = (tool.translation() - target.translation()).norm();
    const double rotation_error = angle_between(tool.linear(), target.linear());
    EXPECT_TRUE(tool.translation().allFinite());
    if (position_error < 0.005 && rotation_error < 3.0 * M_PI / 180.0) ++reached;
    else ADD_FAILURE() << "trial " << trial << ": " << 1000 * position_error << " mm, "
                       << rotation_error * 180 / M_PI << " deg from " << target.translation().transpose();
  }
  EXPECT_EQ(reached, trials);
}

TEST(ArmControl, UnreachableTargetIsClampedAndReportedWithoutNaN) {
  ArmScene scene(false);
  const ControlReport report = scene.move(Vec3d(1.5, 0.0, 0.3), ArmScene::top_down(0), 1.0, 3);
  EXPECT_FALSE(report.reachable);
  EXPECT_GT(report.position_error, 0.8);
  EXPECT_TRUE(scene.controller->tool_pose().translation().allFinite());
  EXPECT_TRUE(scene.controller->joint_positions().allFinite());
}

TEST(ArmControl, NonFiniteTargetIsRefused) {
  ArmScene scene(false);
  GAMBENCH_EXPECT_THROWS_MESSAGE(scene.controller->apply(Vec3d(std::nan(""), 0, 0.2), Vec3d::Zero(), 1.0, 100),
                                 std::invalid_argument, ::testing::StrEq("non-finite end-effector target"));
}

// SimplerEnv's convention: the command's sign decides, so a small command still opens
// or closes the fingers all the way.
TEST(ArmControl, GripperCommandSignDecidesFullyOpenOrClosed) {
  ArmScene scene(false);
  const Vec3d above(0.3, 0.0, 0.15);
  scene.move(above, ArmScene::top_down(0), -0.1, 4);
  EXPECT_LT(scene.controller->gripper_state(), -0.95);
  scene.move(above, ArmScene::top_down(0), 0.1, 4);
  EXPECT_GT(scene.controller->gripper_state(), 0.95);
  scene.move(above, ArmScene::top_down(0), 0.0, 4);
  EXPECT_GT(scene.controller->gripper_state(), 0.95) << "a command of exactly 0 opens";
}

// Down over the block, close, lift: the block must come up with the gripper.
struct PickOutcome {
  GraspState grasp;
  double block_height = 0;
};

PickOutcome pick(bool close, double yaw) {
  ArmScene scene(true, Vec3d(0.3, 0.0, 0.015));
  const Mat3d down = ArmScene::top_down(yaw);
  scene.move(Vec3d(0.3, 0.0, 0.10), down, 1.0, 6);
  scene.move(Vec3d(0.3, 0.0, 0.018), down, 1.0, 6);
  scene.move(Vec3d(0.3, 0.0, 0.018), down, close ? -1.0 : 1.0, 4);
  PickOutcome outcome;
  outcome.grasp = scene.controller->grasp("block");
  scene.move(Vec3d(0.3, 0.0, 0.12), down, close ? -1.0 : 1.0, 6);
  outcome.block_height = scene.world->object("block").pose().translation().z();
  return outcome;
}

TEST(Grasp, ClosedGripperOnABlockIsAGraspAndLiftsIt) {
  for (double yaw : {0.0, M_PI / 2}) {
    const PickOutcome outcome = pick(true, yaw);
    EXPECT_TRUE(outcome.grasp.grasped) << "yaw " << yaw;
    EXPECT_GT(outcome.block_height, 0.08) << "yaw " << yaw << ": block not lifted";
  }
}

TEST(Grasp, OpenGripperAroundABlockIsNotAGrasp) {
  const PickOutcome outcome = pick(false, 0.0);
  EXPECT_FALSE(outcome.grasp.grasped);
  EXPECT_LT(outcome.block_height, 0.03);
}

TEST(Determinism, SameActionsGiveBitIdenticalStates) {
  auto run = [] {
    ArmScene scene(true, Vec3d(0.28, 0.03, 0.015));
    std::vector<double> trace;
    const Mat3d down = ArmScene::top_down(0.3);
    for (int i = 0; i < 8; ++i) {
      scene.move(Vec3d(0.28, 0.03, 0.12 - 0.013 * i), down, i < 6 ? 1.0 : -1.0);
      for (double q : scene.controller->all_joint_positions()) trace.push_back(q);
      const Transform block = scene.world->object("block").pose();
      for (int k = 0; k < 3; ++k) trace.push_back(block.translation()[k]);
      for (int k = 0; k < 9; ++k) trace.push_back(block.linear().data()[k]);
    }
    return trace;
  };
  const auto a = run();
  const auto b = run();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "value " << i << " differs";
}

}  // namespace
}  // namespace gambench::sim
