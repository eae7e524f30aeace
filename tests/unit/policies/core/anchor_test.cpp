#include "policy_core/anchor.hpp"

#include <gtest/gtest.h>

#include "policy_core/rotation.hpp"
#include "test_chunks.hpp"
#include "../../../support/expect_throws_message.hpp"

namespace gambench::policy_core {
namespace {

using test::f64;

double max_abs(const torch::Tensor& t) { return t.abs().max().item<double>(); }

torch::Tensor pose_of_waypoint(const torch::Tensor& chunk, int64_t t) { return chunk.select(1, t).narrow(1, 0, 6); }

TEST(Anchor, SafShapeAnchoredOnItsOwnFirstWaypointRecoversTheChunk) {
  // The frame implied by waypoint 0 and sigma must be the chunk's own SAF frame, so the
  // decoded chunk is the original whichever branch of U the SAF rules picked.
  torch::Generator generator = at::detail::createCPUGenerator(3);
  for (const auto& chunk : {test::curved_chunk(31, generator), test::planar_chunk(31), test::straight_chunk(31)}) {
    const SafResult result = saf(chunk);
    const SafFrame frame = anchored_frame(result.canonical, result.frame.sigma, pose_of_waypoint(chunk, 0));
    EXPECT_LT(max_abs(frame.mu - result.frame.mu), 1e-9);
    EXPECT_LT(max_abs(frame.basis - result.frame.basis), 1e-9);
    EXPECT_LT(max_abs(decanonicalize(result.canonical, frame).narrow(2, 0, 3) - chunk.narrow(2, 0, 3)), 1e-9);
  }
}

TEST(Anchor, SafShapeFollowsTheObservedPose) {
  // Anchored on a moved and turned pose, the decoded chunk starts exactly there and keeps
  // its shape: distances between waypoints are those of the original chunk.
  torch::Generator generator = at::detail::createCPUGenerator(4);
  const auto chunk = test::curved_chunk(31, generator);
  const SafResult result = saf(chunk);
  const auto pose = torch::tensor({{0.1, -0.2, 0.3, 0.4, -1.2, 0.7}}, f64());
  const auto decoded = decanonicalize(result.canonical, anchored_frame(result.canonical, result.frame.sigma, pose));
  EXPECT_LT(max_abs(decoded.select(1, 0).narrow(1, 0, 3) - pose.narrow(1, 0, 3)), 1e-9);
  EXPECT_LT(test::rotation_difference(decoded.select(1, 0).narrow(1, 3, 3), pose.narrow(1, 3, 3)), 1e-9);
  const auto steps = [](const torch::Tensor& c) { return (c.narrow(1, 1, 30) - c.narrow(1, 0, 30)).narrow(2, 0, 3).norm(2, 2); };
  EXPECT_LT(max_abs(steps(decoded) - steps(chunk)), 1e-9);
}

TEST(Anchor, PositionAnchorMovesOnlyTheCentroid) {
  // U and sigma stay as given; the decoded chunk starts on the observed position and
  // every waypoint is shifted by the same vector.
  torch::Generator generator = at::detail::createCPUGenerator(5);
  const auto chunk = test::curved_chunk(31, generator);
  const SafResult result = saf(chunk);
  const auto pose = torch::tensor({{0.1, -0.2, 0.3, 0.4, -1.2, 0.7}}, f64());
  const SafFrame frame = position_anchored_frame(result.canonical, result.frame, pose);
  EXPECT_TRUE(torch::equal(frame.basis, result.frame.basis));
  EXPECT_TRUE(torch::equal(frame.sigma, result.frame.sigma));
  const auto decoded = decanonicalize(result.canonical, frame).narrow(2, 0, 3);
  EXPECT_LT(max_abs(decoded.select(1, 0) - pose.narrow(1, 0, 3)), 1e-9);
  const auto shift = decoded - chunk.narrow(2, 0, 3);
  EXPECT_LT(max_abs(shift - shift.select(1, 0).unsqueeze(1)), 1e-9);
  EXPECT_THROW(position_anchored_frame(result.canonical, result.frame, torch::zeros({2, 6}, f64())),
               std::invalid_argument);
}

TEST(Anchor, UprightAnchorKeepsUAboutTheVerticalAndStartsOnThePose) {
  // An upright shape anchored on a tilted pose: U is the yaw nearest to R_ee R_c0^T and
  // waypoint 0 still lands on the observed position.
  torch::Generator generator = at::detail::createCPUGenerator(6);
  SafOptions options;
  options.axes = SafAxes::upright;
  const auto chunk = test::curved_chunk(31, generator);
  const SafResult result = saf(chunk, options);
  const SafFrame own = anchored_frame(result.canonical, result.frame.sigma, pose_of_waypoint(chunk, 0), true);
  EXPECT_LT(max_abs(own.basis - result.frame.basis), 1e-9);
  EXPECT_LT(max_abs(own.mu - result.frame.mu), 1e-9);
  const auto pose = torch::tensor({{0.1, -0.2, 0.3, 0.4, -1.2, 0.7}}, f64());
  const SafFrame frame = anchored_frame(result.canonical, result.frame.sigma, pose, true);
  EXPECT_LT(max_abs(frame.basis[0].select(1, 2) - torch::tensor({0.0, 0.0, 1.0}, f64())), 1e-12);
  const auto decoded = decanonicalize(result.canonical, frame);
  EXPECT_LT(max_abs(decoded.select(1, 0).narrow(1, 0, 3) - pose.narrow(1, 0, 3)), 1e-9);
}

TEST(Anchor, MismatchedShapesAreRefused) {
  const auto chunk = test::straight_chunk(10);
  const auto sigma = torch::ones({1}, f64());
  GAMBENCH_EXPECT_THROWS_MESSAGE(
      anchored_frame(chunk, sigma, torch::zeros({2, 6}, f64())), std::invalid_argument,
      ::testing::StrEq("anchoring needs canonical shapes (B, T, 7), sigma (B) and poses (B, 6)"));
  EXPECT_THROW(anchored_frame(chunk, sigma, torch::zeros({1, 7}, f64())), std::invalid_argument);
  EXPECT_THROW(anchored_frame(chunk, torch::ones({2}, f64()), torch::zeros({1, 6}, f64())), std::invalid_argument);
}

}  // namespace
}  // namespace gambench::policy_core
