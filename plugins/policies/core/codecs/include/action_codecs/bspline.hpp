// Clamped uniform B-splines on [0, 1] (BEAST's chunk representation): the basis, a
// ridge least-squares fit of control points to a chunk, and the curve they give.
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace gambench::action_codecs {

class ClampedBSpline final {
 public:
  // `control_points` basis functions of `degree` (0: piecewise constant), on knots
  // clamped at 0 and 1 (degree + 1 each) with uniform interior knots. Throws
  // std::invalid_argument on degree < 0 or control_points <= degree.
  ClampedBSpline(int control_points, int degree);

  int control_points() const { return control_points_; }
  int degree() const { return degree_; }
  const std::vector<double>& knots() const { return knots_; }

  // Every basis function at `t` in [0, 1] (clamped there); they sum to 1.
  Eigen::VectorXd basis(double t) const;
  // The basis at `samples` parameters spread evenly over [0, 1] (one row per sample).
  Eigen::MatrixXd design_matrix(Eigen::Index samples) const;
  // Control points (control_points x dimensions) minimising |B c - values|^2 + ridge
  // |c|^2, for `values` (samples x dimensions) at evenly spread parameters.
  Eigen::MatrixXd fit(const Eigen::MatrixXd& values, double ridge) const;
  // The curve of `control` at `samples` evenly spread parameters.
  Eigen::MatrixXd evaluate(const Eigen::MatrixXd& control, Eigen::Index samples) const;

 private:
  int control_points_, degree_;
  std::vector<double> knots_;
};

}  // namespace gambench::action_codecs
