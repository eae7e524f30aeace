#include "policy_core/rotation.hpp"

#include <gtest/gtest.h>

#include "test_chunks.hpp"

namespace gambench::policy_core {
namespace {

using test::f64;

// Rotation vectors with angles spread over [0, pi], plus the hard cases: exactly zero,
// tiny, and within 1e-9 of pi.
torch::Tensor test_rotvecs() {
  torch::Generator generator = at::detail::createCPUGenerator(7);
  auto axes = torch::randn({64, 3}, generator, f64());
  axes = axes / axes.norm(2, -1, true);
  const auto angles = torch::cat({torch::tensor({0.0, 1e-12, 1e-7, 1e-4, 3e-4, M_PI - 1e-9, M_PI - 1e-6, M_PI}, f64()),
                                  torch::linspace(0.01, M_PI - 0.01, 56, f64())});
  return axes * angles.unsqueeze(-1);
}

double max_abs(const torch::Tensor& t) { return t.abs().max().item<double>(); }

TEST(Rotation, MatricesAreProperOrthonormal) {
  const auto r = rotvec_to_matrix(test_rotvecs());
  const auto eye = torch::eye(3, f64()).expand_as(r);
  EXPECT_LT(max_abs(r.matmul(r.transpose(-1, -2)) - eye), 1e-12);
  EXPECT_LT(max_abs(torch::linalg::det(r) - 1.0), 1e-12);
}

TEST(Rotation, RotvecMatrixRoundTripNearZeroAndPi) {
  const auto v = test_rotvecs();
  const auto back = matrix_to_rotvec(rotvec_to_matrix(v));
  // Near pi, v and -v are the same rotation; compare as rotations, then as vectors elsewhere.
  EXPECT_LT(test::rotation_difference(back, v), 1e-9);
  const auto angles = v.norm(2, -1);
  const auto away_from_pi = angles < M_PI - 1e-3;
  EXPECT_LT(max_abs(back.index({away_from_pi}) - v.index({away_from_pi})), 1e-9);
  EXPECT_LE(back.norm(2, -1).max().item<double>(), M_PI + 1e-12);
}

TEST(Rotation, QuaternionRoundTripsBothWays) {
  const auto v = test_rotvecs();
  const auto q = rotvec_to_quaternion(v);
  EXPECT_LT(max_abs(q.norm(2, -1) - 1.0), 1e-12);
  EXPECT_LT(test::rotation_difference(quaternion_to_rotvec(q), v), 1e-9);
  const auto r = rotvec_to_matrix(v);
  const auto q_from_matrix = matrix_to_quaternion(r);
  EXPECT_LT(max_abs(quaternion_to_matrix(q_from_matrix) - r), 1e-9);
  EXPECT_GE(q_from_matrix.select(-1, 0).min().item<double>(), 0.0);  // w >= 0
}

TEST(Rotation, SixDRoundTripAndGramSchmidtGivesAProperRotation) {
  const auto r = rotvec_to_matrix(test_rotvecs());
  EXPECT_LT(max_abs(sixd_to_matrix(matrix_to_sixd(r)) - r), 1e-12);
  torch::Generator generator = at::detail::createCPUGenerator(3);
  const auto arbitrary = sixd_to_matrix(torch::randn({100, 6}, generator, f64()));
  EXPECT_LT(max_abs(arbitrary.matmul(arbitrary.transpose(-1, -2)) - torch::eye(3, f64())), 1e-12);
  EXPECT_LT(max_abs(torch::linalg::det(arbitrary) - 1.0), 1e-12);
}

TEST(Rotation, ComposingMatchesAddingAnglesAboutOneAxis) {
  const auto axis = torch::tensor({0.0, 0.6, 0.8}, f64());
  const auto composed = compose(rotvec_to_matrix(0.4 * axis), rotvec_to_matrix(0.9 * axis));
  EXPECT_LT(max_abs(matrix_to_rotvec(composed) - 1.3 * axis), 1e-12);
}

TEST(Rotation, GradientsAreFiniteAtZeroAndNearPi) {
  for (double angle : {0.0, 1e-8, M_PI - 1e-7}) {
    auto v = (angle * torch::tensor({0.6, 0.0, 0.8}, f64())).requires_grad_(true);
    auto loss = matrix_to_rotvec(rotvec_to_matrix(v)).sum() + rotvec_to_quaternion(v).sum();
    loss.backward();
    EXPECT_TRUE(torch::isfinite(v.grad()).all().item<bool>()) << "angle " << angle;
  }
}

}  // namespace
}  // namespace gambench::policy_core
