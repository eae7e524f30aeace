#include "policy_core/chunk_frame.hpp"

#include <gtest/gtest.h>

#include "policy_core/rotation.hpp"
#include "policy_core/saf.hpp"
#include "test_chunks.hpp"
#include "../../../support/expect_throws_message.hpp"

namespace gambench::policy_core {
namespace {

using test::f64;
using torch::indexing::Slice;

double max_abs(const torch::Tensor& t) { return t.abs().max().item<double>(); }

// (N, 1 + T, 7): an observed pose as waypoint 0, then the chunk.
torch::Tensor with_first_pose(const torch::Tensor& chunk, const torch::Tensor& pose) {
  const auto first = torch::cat({pose, torch::ones({pose.size(0), 1}, f64())}, 1).unsqueeze(1);
  return torch::cat({first, chunk}, 1);
}

TEST(ChunkFrame, ChunksRoundTripThroughTheObservedPosesFrame) {
  torch::Generator generator = at::detail::createCPUGenerator(5);
  const auto chunk = test::curved_chunk(30, generator);
  const auto pose = torch::tensor({{0.2, -0.1, 0.15, 0.3, 2.9, -0.2}}, f64());
  const auto relative = chunks_relative_to_first_pose(with_first_pose(chunk, pose));
  ASSERT_EQ(relative.sizes(), chunk.sizes());
  const auto back = chunks_from_pose_frame(relative, pose);
  EXPECT_LT(max_abs(back.narrow(2, 0, 3) - chunk.narrow(2, 0, 3)), 1e-12);
  EXPECT_LT(test::rotation_difference(back.narrow(2, 3, 3).reshape({-1, 3}), chunk.narrow(2, 3, 3).reshape({-1, 3})),
            1e-9);
  EXPECT_TRUE(torch::equal(back.narrow(2, 6, 1), chunk.narrow(2, 6, 1)));  // gripper commands untouched
}

TEST(ChunkFrame, TheRelativeChunkIsTheSameWhereverAndHoweverTheSceneIsTurned) {
  // Moving the pose and its chunk together in the table plane, and turning both about
  // the vertical, leaves the relative chunk unchanged: the pose anchor sees only shape.
  torch::Generator generator = at::detail::createCPUGenerator(6);
  const auto chunk = test::curved_chunk(30, generator);
  const auto pose = torch::tensor({{0.2, -0.1, 0.15, 0.3, 2.9, -0.2}}, f64());
  const double yaw = 1.1;
  const auto turn = torch::tensor({{std::cos(yaw), -std::sin(yaw), 0.0}, {std::sin(yaw), std::cos(yaw), 0.0},
                                   {0.0, 0.0, 1.0}}, f64());
  const auto offset = torch::tensor({0.07, -0.12, 0.0}, f64());
  const auto move = [&](const torch::Tensor& waypoints) {  // (N, T, >= 6)
    const auto positions = torch::matmul(waypoints.narrow(2, 0, 3), turn.t()) + offset;
    const auto rotations = matrix_to_rotvec(torch::matmul(turn, rotvec_to_matrix(waypoints.narrow(2, 3, 3))));
    return torch::cat({positions, rotations, waypoints.narrow(2, 6, waypoints.size(2) - 6)}, 2);
  };
  const auto moved_pose = move(pose.unsqueeze(1)).squeeze(1);
  const auto relative = chunks_relative_to_first_pose(with_first_pose(chunk, pose));
  const auto moved_relative = chunks_relative_to_first_pose(with_first_pose(move(chunk), moved_pose));
  EXPECT_LT(max_abs(moved_relative.narrow(2, 0, 3) - relative.narrow(2, 0, 3)), 1e-12);
  EXPECT_LT(test::rotation_difference(moved_relative.narrow(2, 3, 3).reshape({-1, 3}),
                                      relative.narrow(2, 3, 3).reshape({-1, 3})),
            1e-9);
}

TEST(ChunkFrame, TheObservedPoseItselfBecomesTheOriginFacingAlongX) {
  // A top-down gripper heading at yaw psi: its own pose, relative to itself, sits at the
  // origin with heading 0.
  const double psi = 0.8;
  const auto down = torch::tensor({{1.0, 0.0, 0.0}, {0.0, -1.0, 0.0}, {0.0, 0.0, -1.0}}, f64());
  const auto heading = torch::tensor({{std::cos(psi), -std::sin(psi), 0.0}, {std::sin(psi), std::cos(psi), 0.0},
                                      {0.0, 0.0, 1.0}}, f64());
  const auto rotation = matrix_to_rotvec(torch::matmul(heading, down)).view({1, 3});
  const auto pose = torch::cat({torch::tensor({{0.3, 0.1, 0.2}}, f64()), rotation}, 1);
  const auto relative = chunks_relative_to_first_pose(with_first_pose(with_first_pose(torch::zeros({1, 0, 7}, f64()), pose), pose));
  EXPECT_LT(max_abs(relative.narrow(2, 0, 3)), 1e-12);
  EXPECT_NEAR(heading_yaw(rotvec_to_matrix(relative.narrow(2, 3, 3))).item<double>(), 0.0, 1e-9);
}

TEST(ChunkFrame, MisshapenInputsAreRefusedWithTheirShape) {
  EXPECT_THROW(chunks_relative_to_first_pose(torch::zeros({2, 1, 7}, f64())), std::invalid_argument);
  GAMBENCH_EXPECT_THROWS_MESSAGE(chunks_from_pose_frame(torch::zeros({2, 5, 7}, f64()), torch::zeros({1, 6}, f64())),
                                 std::invalid_argument,
                                 ::testing::StrEq("chunks_from_pose_frame: expected (2, 6) poses, got [1, 6]"));
}

}  // namespace
}  // namespace gambench::policy_core
