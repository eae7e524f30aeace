#include "action_codecs/dct.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace gambench::action_codecs {

Eigen::MatrixXd dct_matrix(Eigen::Index length) {
  if (length < 1) throw std::invalid_argument("dct_matrix: length must be at least 1");
  Eigen::MatrixXd matrix(length, length);
  const double n_total = static_cast<double>(length);
  for (Eigen::Index k = 0; k < length; ++k) {
    const double scale = std::sqrt((k == 0 ? 1.0 : 2.0) / n_total);
    for (Eigen::Index n = 0; n < length; ++n) {
      matrix(k, n) = scale * std::cos(std::numbers::pi * (static_cast<double>(n) + 0.5) * static_cast<double>(k) / n_total);
    }
  }
  return matrix;
}

Eigen::MatrixXd dct(const Eigen::MatrixXd& signal) { return dct_matrix(signal.rows()) * signal; }

Eigen::MatrixXd inverse_dct(const Eigen::MatrixXd& coefficients) {
  return dct_matrix(coefficients.rows()).transpose() * coefficients;
}

}  // namespace gambench::action_codecs
