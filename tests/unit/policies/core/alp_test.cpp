#include "policy_core/alp.hpp"

#include <gtest/gtest.h>

#include "test_chunks.hpp"
#include "../../../support/expect_throws_message.hpp"

namespace gambench::policy_core {
namespace {

using test::f64;
using torch::indexing::Ellipsis;
using torch::indexing::Slice;

double max_abs(const torch::Tensor& t) { return t.abs().max().item<double>(); }

// The corners of a polyline path (1, 5, 7); the gripper closes in place at the fourth.
torch::Tensor path_corners() {
  return torch::tensor({{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0},
                        {0.1, 0.0, 0.0, 0.0, 0.0, 0.3, 1.0},
                        {0.1, 0.1, 0.05, 0.2, 0.0, 0.3, 1.0},
                        {0.1, 0.1, 0.05, 0.2, 0.0, 0.3, -1.0},
                        {0.0, 0.15, 0.2, 0.2, 0.1, 0.3, -1.0}},
                       f64())
      .unsqueeze(0);
}

// A path with corners (the polyline through `corners`), sampled at arc-length fractions
// `fractions` (monotone, from 0 to 1). Every sampling that contains the corners traces
// the same polyline, so the same path at different speeds.
torch::Tensor sample_path(const torch::Tensor& fractions) {
  const auto corners = path_corners();
  const auto knots = cumulative_arc_length(corners);
  const auto total = knots[0][-1];
  return interpolate_at_arc_length(corners, knots, (fractions * total).unsqueeze(0));
}

// Monotone sample fractions including every corner's own fraction.
torch::Tensor fractions_with_corners(const torch::Tensor& warped) {
  const auto corners = path_corners();
  const auto knots = cumulative_arc_length(corners)[0];
  const auto corner_fractions = knots / knots[-1];
  return std::get<0>(at::_unique(torch::cat({warped, corner_fractions}), true, false));
}

TEST(ArcLength, StrictlyIncreasesEvenWhereOnlyTheGripperMoves) {
  const auto chunk = test::stationary_chunk(10);
  const auto u = cumulative_arc_length(chunk)[0];
  EXPECT_EQ(u[0].item<double>(), 0.0);
  EXPECT_GT((u.index({Slice(1)}) - u.index({Slice(0, -1)})).min().item<double>(), 0.0);
  // Fully still: still strictly increasing (by the epsilon), and finite to interpolate.
  const auto still = torch::zeros({1, 5, 7}, f64());
  const auto v = cumulative_arc_length(still)[0];
  EXPECT_GT((v.index({Slice(1)}) - v.index({Slice(0, -1)})).min().item<double>(), 0.0);
  EXPECT_TRUE(torch::isfinite(alp_target(still, still)).all().item<bool>());
}

TEST(Alp, SamePathAtAnyTimingGivesTheSameTarget) {
  // Three timings of one path: uniform, slow start, fast start.
  const auto base = torch::linspace(0, 1, 25, f64());
  const auto timings = {fractions_with_corners(base), fractions_with_corners(base.pow(3)),
                        fractions_with_corners(base.sqrt())};
  torch::Generator generator = at::detail::createCPUGenerator(8);
  const auto predicted = sample_path(std::get<0>(torch::rand({20}, generator, f64()).sort())) +
                         0.01 * torch::randn({1, 20, 7}, generator, f64());
  std::vector<torch::Tensor> targets;
  for (const auto& fractions : timings) targets.push_back(alp_target(sample_path(fractions), predicted));
  for (std::size_t i = 1; i < targets.size(); ++i) EXPECT_LT(max_abs(targets[i] - targets[0]), 1e-6) << i;
}

TEST(Alp, PredictionOnThePathHasZeroLossWhateverItsSpeed) {
  const auto ground_truth = sample_path(fractions_with_corners(torch::linspace(0, 1, 30, f64())));
  for (double exponent : {1.0, 0.5, 2.0, 4.0}) {
    // Starts at the path's start and covers a prefix of it, at a non-uniform speed, with
    // samples on the corners so its own arc length equals the path's.
    const auto fractions = fractions_with_corners(0.8 * torch::linspace(0, 1, 12, f64()).pow(exponent));
    const auto kept = fractions.index({fractions <= 0.8 + 1e-12});
    const auto predicted = sample_path(kept);
    const auto target = alp_target(ground_truth, predicted);
    EXPECT_LT(max_abs(target - predicted), 1e-6) << "exponent " << exponent;
  }
}

TEST(Alp, ATimeIndexedTargetWouldPenaliseTheSameRetimedPrediction) {
  // The contrast that motivates ALP: MSE against time-indexed ground truth is not zero.
  const auto ground_truth = sample_path(fractions_with_corners(torch::linspace(0, 1, 30, f64())));
  const auto predicted = sample_path(fractions_with_corners(torch::linspace(0, 1, 30, f64()).pow(2)));
  ASSERT_EQ(predicted.sizes(), ground_truth.sizes());
  EXPECT_GT(max_abs(predicted - ground_truth), 1e-2);
  EXPECT_LT(max_abs(alp_target(ground_truth, predicted) - predicted), 1e-6);
}

TEST(Alp, TargetsBeyondTheGroundTruthClampToItsEnd) {
  const auto ground_truth = sample_path(torch::linspace(0, 1, 10, f64()));
  const auto far = ground_truth * 3.0;  // a longer prediction
  const auto target = alp_target(ground_truth, far);
  EXPECT_LT(max_abs(target[0][-1] - ground_truth[0][-1]), 1e-12);
}

TEST(Alp, GradientWithRespectToThePredictionMatchesFiniteDifferences) {
  torch::Generator generator = at::detail::createCPUGenerator(12);
  const auto ground_truth = sample_path(torch::linspace(0, 1, 20, f64()));
  const auto base = sample_path(torch::linspace(0, 0.7, 10, f64())) + 0.02 * torch::randn({1, 10, 7}, generator, f64());
  auto loss_of = [&](const torch::Tensor& predicted) {
    return (alp_target(ground_truth, predicted) - predicted).pow(2).sum() + velocity_loss(predicted, base * 0.9);
  };
  auto predicted = base.clone().requires_grad_(true);
  loss_of(predicted).backward();
  const auto analytic = predicted.grad();
  const double h = 1e-6;
  const auto flat = base.flatten();
  double worst = 0;
  for (int64_t i = 0; i < flat.size(0); ++i) {
    auto plus = flat.clone(), minus = flat.clone();
    plus[i] += h;
    minus[i] -= h;
    const double numeric = (loss_of(plus.view_as(base)).item<double>() - loss_of(minus.view_as(base)).item<double>()) /
                           (2 * h);
    worst = std::max(worst, std::abs(numeric - analytic.flatten()[i].item<double>()));
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(Alp, GradientFlowsIntoThePredictedArcLength) {
  // Only the arc length of the prediction changes the target: moving the second point
  // along the path moves the target with it.
  const auto ground_truth = sample_path(torch::linspace(0, 1, 20, f64()));
  auto predicted = sample_path(torch::linspace(0, 0.5, 5, f64())).clone().requires_grad_(true);
  alp_target(ground_truth, predicted).sum().backward();
  EXPECT_GT(predicted.grad().abs().sum().item<double>(), 0.0);
}

TEST(VelocityLoss, ZeroWhenStridesMatchAndPositiveOtherwise) {
  torch::Generator generator = at::detail::createCPUGenerator(13);
  const auto gt = test::curved_chunk(30, generator);
  EXPECT_LT(velocity_loss(gt, gt).item<double>(), 1e-20);
  // Same strides, different direction: a rigidly moved copy also matches.
  const auto rotated = test::transform_chunk(gt, test::random_rotations(1, generator)[0], 1.0,
                                             torch::tensor({1.0, 2.0, 3.0}, f64()));
  auto rotated_positions_only = gt.clone();
  rotated_positions_only.index_put_({Ellipsis, Slice(0, 3)}, rotated.index({Ellipsis, Slice(0, 3)}));
  EXPECT_LT(velocity_loss(rotated_positions_only, gt).item<double>(), 1e-20);
  // Half speed and a stationary prediction both cost something.
  auto slower = gt.clone();
  slower.index_put_({Ellipsis, Slice(0, 3)}, gt.index({Ellipsis, Slice(0, 3)}) * 0.5);
  EXPECT_GT(velocity_loss(slower, gt).item<double>(), 1e-6);
  EXPECT_GT(velocity_loss(gt.index({Slice(), Slice(0, 1)}).expand_as(gt).contiguous(), gt).item<double>(), 1e-6);
}

TEST(Alp, RejectsMismatchedShapesNamingThem) {
  GAMBENCH_EXPECT_THROWS_MESSAGE(alp_target(torch::zeros({2, 10, 7}, f64()), torch::zeros({3, 10, 7}, f64())),
                                 std::invalid_argument,
                                 ::testing::StrEq("alp_target: batch sizes differ: [2, 10, 7] vs [3, 10, 7]"));
}

}  // namespace
}  // namespace gambench::policy_core
