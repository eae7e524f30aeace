#include "action_codecs/bspline.hpp"

#include <algorithm>
#include <stdexcept>

namespace gambench::action_codecs {

ClampedBSpline::ClampedBSpline(int control_points, int degree) : control_points_(control_points), degree_(degree) {
  if (degree_ < 0) throw std::invalid_argument("ClampedBSpline: the degree must be at least 0");
  if (control_points_ <= degree_) throw std::invalid_argument("ClampedBSpline: needs more control points than its degree");
  const int spans = control_points_ - degree_;
  knots_.assign(static_cast<std::size_t>(degree_), 0.0);
  for (int i = 0; i <= spans; ++i) knots_.push_back(static_cast<double>(i) / static_cast<double>(spans));
  knots_.insert(knots_.end(), static_cast<std::size_t>(degree_), 1.0);
}

// Cox-de Boor, from the degree-0 indicator of the span holding t upwards.
Eigen::VectorXd ClampedBSpline::basis(double t) const {
  t = std::clamp(t, 0.0, 1.0);
  const auto& u = knots_;
  const int spans = control_points_ - degree_;
  // The span [u_s, u_s+1) holding t; t = 1 belongs to the last one.
  const int span = degree_ + std::min(static_cast<int>(t * spans), spans - 1);
  Eigen::VectorXd n = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(u.size()) - 1);
  n(span) = 1.0;
  for (int p = 1; p <= degree_; ++p) {
    for (int i = 0; i + p + 1 < static_cast<int>(u.size()); ++i) {
      const double left = u[i + p] > u[i] ? (t - u[i]) / (u[i + p] - u[i]) * n(i) : 0.0;
      const double right = u[i + p + 1] > u[i + 1] ? (u[i + p + 1] - t) / (u[i + p + 1] - u[i + 1]) * n(i + 1) : 0.0;
      n(i) = left + right;
    }
  }
  return n.head(control_points_);
}

Eigen::MatrixXd ClampedBSpline::design_matrix(Eigen::Index samples) const {
  if (samples < 1) throw std::invalid_argument("ClampedBSpline: needs at least one sample");
  Eigen::MatrixXd design(samples, control_points_);
  for (Eigen::Index s = 0; s < samples; ++s) {
    const double t = samples == 1 ? 0.0 : static_cast<double>(s) / static_cast<double>(samples - 1);
    design.row(s) = basis(t).transpose();
  }
  return design;
}

Eigen::MatrixXd ClampedBSpline::fit(const Eigen::MatrixXd& values, double ridge) const {
  if (ridge < 0) throw std::invalid_argument("ClampedBSpline: the ridge weight must not be negative");
  const Eigen::MatrixXd design = design_matrix(values.rows());
  const Eigen::MatrixXd normal =
      design.transpose() * design + ridge * Eigen::MatrixXd::Identity(control_points_, control_points_);
  return normal.ldlt().solve(design.transpose() * values);
}

Eigen::MatrixXd ClampedBSpline::evaluate(const Eigen::MatrixXd& control, Eigen::Index samples) const {
  if (control.rows() != control_points_) throw std::invalid_argument("ClampedBSpline: wrong number of control points");
  return design_matrix(samples) * control;
}

}  // namespace gambench::action_codecs
