#include "policy_core/saf.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "policy_core/rotation.hpp"
#include "test_chunks.hpp"
#include "../../../support/expect_throws_message.hpp"

namespace gambench::policy_core {
namespace {

using ::testing::HasSubstr;

using test::f64;
using torch::indexing::Ellipsis;
using torch::indexing::Slice;

double max_abs(const torch::Tensor& t) { return t.abs().max().item<double>(); }

// Compares canonical shapes: positions and gripper exactly, rotations as rotations.
void expect_same_canonical(const torch::Tensor& a, const torch::Tensor& b, double tolerance, const std::string& what) {
  EXPECT_LT(max_abs(a.index({Ellipsis, Slice(0, 3)}) - b.index({Ellipsis, Slice(0, 3)})), tolerance) << what;
  EXPECT_LT(test::rotation_difference(a.index({Ellipsis, Slice(3, 6)}), b.index({Ellipsis, Slice(3, 6)})), tolerance)
      << what;
  EXPECT_LT(max_abs(a.index({Ellipsis, 6}) - b.index({Ellipsis, 6})), 1e-15) << what;
}

struct NamedChunk {
  std::string name;
  torch::Tensor chunk;
};

std::vector<NamedChunk> chunks_of_every_kind() {
  torch::Generator generator = at::detail::createCPUGenerator(11);
  return {{"curved", test::curved_chunk(30, generator)},
          {"straight", test::straight_chunk(30)},
          {"planar", test::planar_chunk(30)},
          {"circle", test::circle_chunk(30)},
          {"stationary", test::stationary_chunk(30)}};
}

TEST(Saf, CanonicalShapeIsInvariantToRotationTranslationAndScale) {
  torch::Generator generator = at::detail::createCPUGenerator(5);
  const auto rotations = test::random_rotations(20, generator);
  for (const auto& [name, chunk] : chunks_of_every_kind()) {
    const auto reference = saf(chunk).canonical;
    for (int64_t i = 0; i < rotations.size(0); ++i) {
      const double scale = name == "stationary" ? 1.0 : 0.3 + 2.0 * torch::rand({1}, generator, f64()).item<double>();
      const auto translation = torch::randn({3}, generator, f64());
      const auto moved = test::transform_chunk(chunk, rotations[i], scale, translation);
      expect_same_canonical(saf(moved).canonical, reference, 1e-5, name + " #" + std::to_string(i));
    }
  }
}

SafOptions motion_axes() {
  SafOptions options;
  options.axes = SafAxes::motion;
  return options;
}

TEST(Saf, MotionAxesCanonicalShapeIsInvariantToRotationTranslationAndScale) {
  torch::Generator generator = at::detail::createCPUGenerator(6);
  const auto rotations = test::random_rotations(20, generator);
  for (const auto& [name, chunk] : chunks_of_every_kind()) {
    const auto reference = saf(chunk, motion_axes()).canonical;
    for (int64_t i = 0; i < rotations.size(0); ++i) {
      const double scale = name == "stationary" ? 1.0 : 0.3 + 2.0 * torch::rand({1}, generator, f64()).item<double>();
      const auto moved = test::transform_chunk(chunk, rotations[i], scale, torch::randn({3}, generator, f64()));
      expect_same_canonical(saf(moved, motion_axes()).canonical, reference, 1e-5, name + " #" + std::to_string(i));
    }
  }
}

TEST(Saf, MotionAxesPointAlongTheDisplacementWithTheApproachAxisSecond) {
  torch::Generator generator = at::detail::createCPUGenerator(8);
  const auto chunk = test::curved_chunk(30, generator);
  const auto u = saf_frame(chunk, motion_axes()).basis[0];
  const auto displacement = chunk[0][29].narrow(0, 0, 3) - chunk[0][0].narrow(0, 0, 3);
  EXPECT_LT(max_abs(u.select(1, 0) - displacement / displacement.norm()), 1e-12);
  // u2 lies in the plane of u1 and the first orientation's approach axis, on its side.
  const auto approach = rotvec_to_matrix(chunk.index({Slice(), 0, Slice(3, 6)}))[0].select(1, 2);
  EXPECT_NEAR(u.select(1, 2).dot(approach).item<double>(), 0.0, 1e-12);
  EXPECT_GT(u.select(1, 1).dot(approach).item<double>(), 0.0);
  EXPECT_LT(max_abs(u.matmul(u.transpose(0, 1)) - torch::eye(3, f64())), 1e-12);
  EXPECT_NEAR(torch::linalg::det(u).item<double>(), 1.0, 1e-12);
}

TEST(Saf, MotionAxesWithoutADisplacementAreThePrincipalAxes) {
  // Round a closed circle, or not moving at all: no direction of travel.
  const auto circle = test::circle_chunk(30);
  const auto closed_circle = torch::cat({circle, circle.narrow(1, 0, 1)}, 1);
  for (const auto& chunk : {closed_circle, test::stationary_chunk(30)}) {
    EXPECT_TRUE(torch::equal(saf_frame(chunk, motion_axes()).basis, saf_frame(chunk).basis));
  }
}

SafOptions upright_axes() {
  SafOptions options;
  options.axes = SafAxes::upright;
  return options;
}

torch::Tensor yaw_rotation(double angle) {
  return torch::tensor({{std::cos(angle), -std::sin(angle), 0.0}, {std::sin(angle), std::cos(angle), 0.0}, {0.0, 0.0, 1.0}},
                       f64());
}

// The kinds above plus a vertical descent, whose horizontal spread is zero.
std::vector<NamedChunk> upright_test_chunks() {
  auto chunks = chunks_of_every_kind();
  const auto pitch = torch::tensor({{0.0, 0.0, 1.0}, {0.0, 1.0, 0.0}, {-1.0, 0.0, 0.0}}, f64());  // x onto -z
  const auto straight = test::straight_chunk(30);
  auto descent = straight.clone();
  descent.index_put_({Ellipsis, Slice(0, 3)}, torch::zeros({1, 30, 3}, f64()));
  descent.index_put_({Ellipsis, 2}, -torch::linspace(0, 1, 30, f64()).pow(2) * 0.15);
  chunks.push_back({"vertical", descent});
  chunks.push_back({"tilted straight", test::transform_chunk(straight, pitch, 1.0, torch::zeros({3}, f64()))});
  return chunks;
}

TEST(Saf, UprightAndHeadingAxesCanonicalShapeIsInvariantToYawTranslationAndScale) {
  torch::Generator generator = at::detail::createCPUGenerator(9);
  SafOptions heading;
  heading.axes = SafAxes::heading;
  for (const SafOptions& options : {upright_axes(), heading}) {
    for (const auto& [name, chunk] : upright_test_chunks()) {
      const auto reference = saf(chunk, options).canonical;
      for (int i = 0; i < 20; ++i) {
        const double yaw = -M_PI + 2.0 * M_PI * torch::rand({1}, generator, f64()).item<double>();
        const double scale = name == "stationary" ? 1.0 : 0.3 + 2.0 * torch::rand({1}, generator, f64()).item<double>();
        const auto moved = test::transform_chunk(chunk, yaw_rotation(yaw), scale, torch::randn({3}, generator, f64()));
        expect_same_canonical(saf(moved, options).canonical, reference, 1e-5, name + " #" + std::to_string(i));
      }
    }
  }
}

TEST(Saf, HeadingAxesFollowTheFirstOrientationsHorizontalXAxis) {
  torch::Generator generator = at::detail::createCPUGenerator(13);
  SafOptions heading;
  heading.axes = SafAxes::heading;
  const auto chunk = test::curved_chunk(30, generator);
  const auto u = saf_frame(chunk, heading).basis[0];
  auto x = rotvec_to_matrix(chunk.index({Slice(), 0, Slice(3, 6)}))[0].select(1, 0).clone();
  x[2] = 0.0;
  EXPECT_LT(max_abs(u.select(1, 0) - x / x.norm()), 1e-12);
  EXPECT_LT(max_abs(u.select(1, 2) - torch::tensor({0.0, 0.0, 1.0}, f64())), 1e-12);
  // The positions do not enter: another path from the same first orientation, same U.
  auto other = test::straight_chunk(30);
  other.index_put_({Ellipsis, Slice(3, 6)}, chunk.index({Slice(), Slice(0, 1), Slice(3, 6)}).expand({1, 30, 3}));
  EXPECT_LT(max_abs(saf_frame(other, heading).basis[0] - u), 1e-12);
}

TEST(Saf, HeadingYawOfAGripperPointingDownIsItsYAxisAndMatchesTheHeadingFrame) {
  const auto down = torch::tensor({{0.0, 0.0, 1.0}, {0.0, 1.0, 0.0}, {-1.0, 0.0, 0.0}}, f64());  // x onto -z
  SafOptions heading;
  heading.axes = SafAxes::heading;
  for (double yaw : {0.0, 0.4, -2.5, 3.0}) {
    const auto r = yaw_rotation(yaw);
    EXPECT_NEAR(heading_yaw(r).item<double>(), yaw, 1e-12);
    // x is vertical, so the heading is y: yaw + pi/2, wrapped.
    const double expected = std::remainder(yaw + M_PI / 2, 2 * M_PI);
    EXPECT_NEAR(heading_yaw(r.matmul(down)).item<double>(), expected, 1e-12) << yaw;
    // SAF's heading u1 is the same direction.
    auto chunk = test::straight_chunk(30);
    const auto rotvec = matrix_to_rotvec(r.matmul(down));
    chunk.index_put_({Ellipsis, Slice(3, 6)}, rotvec.expand({1, 30, 3}));
    const auto u1 = saf_frame(chunk, heading).basis[0].select(1, 0);
    EXPECT_NEAR(std::atan2(u1[1].item<double>(), u1[0].item<double>()), expected, 1e-9) << yaw;
  }
  // Batched: the leading shape is kept.
  EXPECT_EQ(heading_yaw(torch::eye(3, f64()).expand({2, 5, 3, 3})).sizes(), (std::vector<int64_t>{2, 5}));
  GAMBENCH_EXPECT_THROWS_MESSAGE(heading_yaw(torch::zeros({4, 3}, f64())), std::invalid_argument,
                                 HasSubstr("(..., 3, 3)"));
}

TEST(Saf, UprightAxesKeepTheTableNormalAndSeeATilt) {
  torch::Generator generator = at::detail::createCPUGenerator(10);
  const auto rotations = test::random_rotations(10, generator);
  for (const auto& [name, chunk] : upright_test_chunks()) {
    for (int64_t i = 0; i < rotations.size(0); ++i) {
      const auto moved = test::transform_chunk(chunk, rotations[i], 1.0, torch::zeros({3}, f64()));
      const auto u = saf_frame(moved, upright_axes()).basis[0];
      EXPECT_LT(max_abs(u.select(1, 2) - torch::tensor({0.0, 0.0, 1.0}, f64())), 1e-12) << name;
      EXPECT_LT(max_abs(u.matmul(u.transpose(0, 1)) - torch::eye(3, f64())), 1e-12) << name;
      EXPECT_NEAR(torch::linalg::det(u).item<double>(), 1.0, 1e-12) << name;
    }
  }
  // A vertical descent stays vertical in canonical coordinates; tilted, it does not.
  const auto descent = upright_test_chunks()[5].chunk;
  const auto canonical = saf(descent, upright_axes()).canonical;
  EXPECT_LT(max_abs(canonical.index({Ellipsis, Slice(0, 2)})), 1e-12);
  const auto tilt = test::random_rotations(1, generator)[0];
  const auto tilted = saf(test::transform_chunk(descent, tilt, 1.0, torch::zeros({3}, f64())), upright_axes()).canonical;
  EXPECT_GT(max_abs(tilted.index({Ellipsis, Slice(0, 2)})), 0.1);
}

TEST(Saf, NearestUprightBasisKeepsYawsAndDropsTilts) {
  torch::Generator generator = at::detail::createCPUGenerator(12);
  for (int i = 0; i < 20; ++i) {
    const double yaw = -M_PI + 2.0 * M_PI * torch::rand({1}, generator, f64()).item<double>();
    const auto upright = yaw_rotation(yaw).unsqueeze(0);
    EXPECT_LT(max_abs(nearest_upright_basis(upright) - upright), 1e-12);
    // A small tilt after the yaw: the nearest rotation about z is the yaw itself.
    const double a = 0.3 * (torch::rand({1}, generator, f64()).item<double>() - 0.5);
    const auto tilt = torch::tensor({{1.0, 0.0, 0.0}, {0.0, std::cos(a), -std::sin(a)}, {0.0, std::sin(a), std::cos(a)}}, f64());
    EXPECT_LT(max_abs(nearest_upright_basis(upright.matmul(tilt)) - upright), 1e-12);
  }
  EXPECT_THROW(nearest_upright_basis(torch::eye(3, f64())), std::invalid_argument);
}

TEST(Saf, AxesAreNamedAsInTheConfigAndAnUnknownNameIsRefusedByName) {
  EXPECT_EQ(saf_axes_named("principal"), SafAxes::principal);
  EXPECT_EQ(saf_axes_named("motion"), SafAxes::motion);
  EXPECT_EQ(saf_axes_named("upright"), SafAxes::upright);
  EXPECT_EQ(saf_axes_named("heading"), SafAxes::heading);
  EXPECT_TRUE(keeps_upright(SafAxes::heading) && keeps_upright(SafAxes::upright));
  EXPECT_FALSE(keeps_upright(SafAxes::principal) || keeps_upright(SafAxes::motion));
  GAMBENCH_EXPECT_THROWS_MESSAGE(saf_axes_named("sideways"), std::invalid_argument, HasSubstr("'sideways'"));
}

TEST(Saf, FrameMovesWithTheChunk) {
  torch::Generator generator = at::detail::createCPUGenerator(9);
  const auto chunk = test::curved_chunk(30, generator);
  const auto rotation = test::random_rotations(1, generator)[0];
  const auto translation = torch::tensor({0.5, -0.2, 0.1}, f64());
  const SafFrame a = saf_frame(chunk);
  const SafFrame b = saf_frame(test::transform_chunk(chunk, rotation, 2.0, translation));
  EXPECT_LT(max_abs(b.mu[0] - (2.0 * rotation.matmul(a.mu[0]) + translation)), 1e-12);
  EXPECT_LT(max_abs(b.basis[0] - rotation.matmul(a.basis[0])), 1e-9);
  EXPECT_NEAR(b.sigma[0].item<double>(), 2.0 * a.sigma[0].item<double>(), 1e-12);
}

TEST(Saf, BasisIsOrthonormalAndProper) {
  for (const auto& [name, chunk] : chunks_of_every_kind()) {
    const auto u = saf_frame(chunk).basis[0];
    EXPECT_LT(max_abs(u.matmul(u.transpose(0, 1)) - torch::eye(3, f64())), 1e-12) << name;
    EXPECT_NEAR(torch::linalg::det(u).item<double>(), 1.0, 1e-12) << name;
  }
}

TEST(Saf, InverseReconstructsTheChunk) {
  for (const auto& [name, chunk] : chunks_of_every_kind()) {
    const SafResult result = saf(chunk);
    const auto back = decanonicalize(result.canonical, result.frame);
    EXPECT_LT(max_abs(back.index({Ellipsis, Slice(0, 3)}) - chunk.index({Ellipsis, Slice(0, 3)})), 1e-12) << name;
    EXPECT_LT(test::rotation_difference(back.index({Ellipsis, Slice(3, 6)}), chunk.index({Ellipsis, Slice(3, 6)})),
              1e-12)
        << name;
  }
}

TEST(Saf, CanonicalPositionsAreCentredWithUnitRmsAndPrincipalAxesInOrder) {
  torch::Generator generator = at::detail::createCPUGenerator(2);
  const auto canonical = saf(test::curved_chunk(30, generator)).canonical;
  const auto p = canonical[0].index({Slice(), Slice(0, 3)});
  EXPECT_LT(max_abs(p.mean(0)), 1e-12);
  EXPECT_NEAR(p.pow(2).sum(-1).mean().item<double>(), 1.0, 1e-12);
  const auto spread = p.pow(2).mean(0);  // variance along each canonical axis
  EXPECT_GT(spread[0].item<double>(), spread[1].item<double>());
  EXPECT_GT(spread[1].item<double>(), spread[2].item<double>());
  const auto scatter = p.transpose(0, 1).matmul(p);
  EXPECT_LT(max_abs(scatter - torch::diag(torch::diag(scatter))), 1e-10);  // decorrelated
}

TEST(Saf, StationaryChunkFloorsSigmaAndStaysFinite) {
  const SafOptions options;
  const SafResult result = saf(test::stationary_chunk(30), options);
  EXPECT_DOUBLE_EQ(result.frame.sigma[0].item<double>(), options.sigma_floor);
  EXPECT_TRUE(torch::isfinite(result.canonical).all().item<bool>());
  EXPECT_LT(max_abs(result.canonical.index({Ellipsis, Slice(0, 3)})), 1e-12);
}

TEST(Saf, GripperPassesThroughUnchanged) {
  for (const auto& [name, chunk] : chunks_of_every_kind()) {
    EXPECT_TRUE(torch::equal(saf(chunk).canonical.index({Ellipsis, 6}), chunk.index({Ellipsis, 6}))) << name;
  }
}

TEST(Saf, ZposeRoundTripsAndPredictedZposeAlwaysGivesAValidFrame) {
  torch::Generator generator = at::detail::createCPUGenerator(4);
  const SafFrame frame = saf_frame(test::curved_chunk(30, generator));
  const auto zpose = frame_to_zpose(frame);
  ASSERT_EQ(zpose.sizes(), (std::vector<int64_t>{1, 10}));
  const SafFrame back = zpose_to_frame(zpose);
  EXPECT_LT(max_abs(back.basis - frame.basis), 1e-12);
  EXPECT_LT(max_abs(back.mu - frame.mu), 1e-15);
  const SafFrame noisy = zpose_to_frame(torch::randn({8, 10}, generator, f64()));
  EXPECT_LT(max_abs(noisy.basis.matmul(noisy.basis.transpose(1, 2)) - torch::eye(3, f64())), 1e-12);
  EXPECT_GE(noisy.sigma.min().item<double>(), SafOptions{}.sigma_floor);
}

TEST(Saf, BatchedFramesEqualOneAtATime) {
  const auto chunks = chunks_of_every_kind();
  std::vector<torch::Tensor> parts;
  for (const auto& c : chunks) parts.push_back(c.chunk);
  const auto batched = saf(torch::cat(parts, 0)).canonical;
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    EXPECT_LT(max_abs(batched[static_cast<int64_t>(i)] - saf(chunks[i].chunk).canonical[0]), 1e-15) << chunks[i].name;
  }
}

TEST(Saf, DecanonicalizeIsDifferentiableInTheFrame) {
  torch::Generator generator = at::detail::createCPUGenerator(6);
  const SafResult result = saf(test::curved_chunk(30, generator));
  auto zpose = frame_to_zpose(result.frame).clone().requires_grad_(true);
  decanonicalize(result.canonical, zpose_to_frame(zpose)).pow(2).sum().backward();
  EXPECT_TRUE(torch::isfinite(zpose.grad()).all().item<bool>());
  EXPECT_GT(zpose.grad().abs().sum().item<double>(), 0.0);
}

TEST(Saf, RejectsChunksOfTheWrongShapeNamingTheShape) {
  GAMBENCH_EXPECT_THROWS_MESSAGE(saf(torch::zeros({2, 30, 6}, f64())), std::invalid_argument,
                                 ::testing::StrEq("saf_frame: expected chunks of shape (B, T, 7), got [2, 30, 6]"));
}

}  // namespace
}  // namespace gambench::policy_core
