#include "action_codecs/bspline.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gambench::action_codecs {
namespace {

// BEAST's setting: 10 control points of degree 4.
const ClampedBSpline kBeast(10, 4);

TEST(ClampedBSpline, HasClampedUniformKnots) {
  const auto& knots = kBeast.knots();
  ASSERT_EQ(knots.size(), 15u);  // control points + degree + 1
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(knots[static_cast<std::size_t>(i)], 0.0);
    EXPECT_EQ(knots[knots.size() - 1 - static_cast<std::size_t>(i)], 1.0);
  }
  EXPECT_DOUBLE_EQ(knots[5], 1.0 / 6.0);
}

TEST(ClampedBSpline, TheBasisIsAPartitionOfUnity) {
  for (const double t : {0.0, 0.05, 0.3333, 0.5, 0.91, 1.0}) {
    const Eigen::VectorXd basis = kBeast.basis(t);
    EXPECT_NEAR(basis.sum(), 1.0, 1e-12) << t;
    EXPECT_GE(basis.minCoeff(), 0.0) << t;
  }
}

TEST(ClampedBSpline, FitsADegreeFourPolynomialExactly) {
  const Eigen::Index samples = 16;
  Eigen::MatrixXd values(samples, 2);
  for (Eigen::Index s = 0; s < samples; ++s) {
    const double t = static_cast<double>(s) / static_cast<double>(samples - 1);
    values(s, 0) = 0.3 - 1.2 * t + 2.0 * std::pow(t, 2) + 0.7 * std::pow(t, 3) - 1.5 * std::pow(t, 4);
    values(s, 1) = std::pow(t - 0.4, 4);
  }
  const Eigen::MatrixXd control = kBeast.fit(values, 0.0);
  EXPECT_LT((kBeast.evaluate(control, samples) - values).cwiseAbs().maxCoeff(), 1e-9);
  // And between the samples too: the polynomial lies in the spline space.
  const Eigen::MatrixXd dense = kBeast.evaluate(control, 101);
  EXPECT_NEAR(dense(50, 1), std::pow(0.5 - 0.4, 4), 1e-9);
}

TEST(ClampedBSpline, TheClampedEndsInterpolateTheEndControlPoints) {
  const Eigen::MatrixXd control = Eigen::MatrixXd::Random(10, 3);
  const Eigen::MatrixXd curve = kBeast.evaluate(control, 9);
  EXPECT_LT((curve.row(0) - control.row(0)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((curve.row(8) - control.row(9)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ClampedBSpline, DegreeZeroIsPiecewiseConstant) {
  const ClampedBSpline gripper(4, 0);
  Eigen::MatrixXd control(4, 1);
  control << 0, 1, 1, 0;
  const Eigen::MatrixXd curve = gripper.evaluate(control, 8);
  for (Eigen::Index s = 0; s < 8; ++s) EXPECT_EQ(curve(s, 0), control(std::min<Eigen::Index>(s * 4 / 7, 3), 0)) << s;
}

TEST(ClampedBSpline, RidgeShrinksTheControlPoints) {
  const Eigen::MatrixXd values = Eigen::MatrixXd::Constant(16, 1, 2.0);
  EXPECT_LT(kBeast.fit(values, 1.0).norm(), kBeast.fit(values, 0.0).norm());
}

TEST(ClampedBSpline, RefusesADegreeWithoutEnoughControlPoints) {
  EXPECT_THROW(ClampedBSpline(4, 4), std::invalid_argument);
  EXPECT_THROW(ClampedBSpline(4, -1), std::invalid_argument);
  EXPECT_THROW(kBeast.fit(Eigen::MatrixXd::Zero(16, 1), -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace gambench::action_codecs
