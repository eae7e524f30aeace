#include "sim/kinematics.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <random>

#include "sim/widowx.hpp"
#include "sim/world.hpp"
#include "../../../support/expect_throws_message.hpp"

namespace gambench::sim {
namespace {

using ::testing::HasSubstr;

class WidowXKinematics : public ::testing::Test {
 protected:
  WidowXKinematics()
      : model_(load_urdf(asset_path("robots/widowx250/widowx250.urdf"))),
        chain_(model_, "ee_gripper_link", widowx_arm_spec().arm_joints) {}
  VectorXd random_q(std::mt19937& rng, double margin = 0.1) const {
    VectorXd q(chain_.dofs());
    for (int i = 0; i < chain_.dofs(); ++i) {
      std::uniform_real_distribution<double> u(chain_.lower()[i] + margin, chain_.upper()[i] - margin);
      q[i] = u(rng);
    }
    return q;
  }
  UrdfModel model_;
  KinematicChain chain_;
};

TEST_F(WidowXKinematics, ZeroPoseMatchesTheLinkOffsets) {
  // At q = 0 the arm points up then forward: TCP x = 0.04975 + 0.175 + 0.075 + 0.065 + 0.094.
  const Transform tool = chain_.forward(VectorXd::Zero(6));
  EXPECT_TRUE(tool.translation().isApprox(Vec3d(0.45875, 0, 0.0716 + 0.03865 + 0.25), 1e-12))
      << tool.translation().transpose();
}

TEST_F(WidowXKinematics, JacobianMatchesFiniteDifferences) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 10; ++trial) {
    const VectorXd q = random_q(rng);
    const auto j = chain_.jacobian(q);
    const double h = 1e-7;
    for (int i = 0; i < 6; ++i) {
      VectorXd plus = q, minus = q;
      plus[i] += h;
      minus[i] -= h;
      const Transform a = chain_.forward(plus), b = chain_.forward(minus);
      const Vec3d linear = (a.translation() - b.translation()) / (2 * h);
      const Vec3d angular = rotation_vector(a.linear() * b.linear().transpose()) / (2 * h);
      EXPECT_LT((linear - j.block<3, 1>(0, i)).norm(), 1e-6) << "joint " << i;
      EXPECT_LT((angular - j.block<3, 1>(3, i)).norm(), 1e-6) << "joint " << i;
    }
  }
}

TEST_F(WidowXKinematics, ForwardKinematicsAgreesWithBulletsLinkFrames) {
  World world;
  auto& arm = world.add_articulated("robot", model_, Transform::Identity(), true);
  std::mt19937 rng(2);
  for (int trial = 0; trial < 5; ++trial) {
    const VectorXd q = random_q(rng);
    std::map<std::string, double> positions;
    for (int i = 0; i < 6; ++i) positions[chain_.joint_names()[static_cast<std::size_t>(i)]] = q[i];
    arm.set_joint_positions(positions);
    const Transform ours = chain_.forward(q);
    const Transform bullets = arm.link_pose("ee_gripper_link");
    EXPECT_LT((ours.translation() - bullets.translation()).norm(), 1e-5);
    EXPECT_LT(rotation_vector(ours.linear() * bullets.linear().transpose()).norm(), 1e-5);
  }
}

TEST_F(WidowXKinematics, InverseReachesRandomReachablePoses) {
  std::mt19937 rng(3);
  int converged = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const VectorXd goal_q = random_q(rng, 0.3);
    const Transform target = chain_.forward(goal_q);
    // Seed from a nearby configuration, as the controller does from the current state.
    const VectorXd seed = goal_q + 0.3 * VectorXd::Random(6);
    const IkResult result = chain_.inverse(target, seed);
    const Transform reached = chain_.forward(result.q);
    EXPECT_NEAR((reached.translation() - target.translation()).norm(), result.position_error, 1e-12);
    converged += result.converged ? 1 : 0;
    EXPECT_TRUE(((result.q.array() >= chain_.lower().array()) && (result.q.array() <= chain_.upper().array())).all());
  }
  EXPECT_GE(converged, 48);
}

TEST_F(WidowXKinematics, UnreachableTargetGivesTheNearestFinitePose) {
  const Transform far = make_transform(Vec3d(2.0, 0, 0.2), Mat3d::Identity());
  const IkResult result = chain_.inverse(far, widowx_home_pose());
  EXPECT_FALSE(result.converged);
  EXPECT_TRUE(result.q.allFinite());
  // The arm's reach from the shoulder is about 0.66 m, so the nearest pose is ~1.34 m short.
  EXPECT_GT(result.position_error, 1.3);
  EXPECT_LT(result.position_error, 1.45);
}

TEST_F(WidowXKinematics, ChainRefusesAJointOffThePath) {
  GAMBENCH_EXPECT_THROWS_MESSAGE(
      KinematicChain(model_, "ee_gripper_link",
                     {"waist", "shoulder", "elbow", "forearm_roll", "wrist_angle", "wrist_rotate", "left_finger"}),
      UrdfError, HasSubstr("joint 'left_finger' is not on the path to 'ee_gripper_link'"));
}

}  // namespace
}  // namespace gambench::sim
