#include "action_codecs/uniform_quantizer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gambench::action_codecs {

double quantile(std::vector<double> values, double q) {
  if (values.empty()) throw std::invalid_argument("quantile: no values");
  if (!(q >= 0.0 && q <= 1.0)) throw std::invalid_argument("quantile: q must lie in [0, 1]");
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return values[below] + fraction * (values[above] - values[below]);
}

UniformQuantizer::UniformQuantizer(std::vector<double> low, std::vector<double> high, int bins)
    : low_(std::move(low)), high_(std::move(high)), bins_(bins) {
  if (bins_ < 1) throw std::invalid_argument("UniformQuantizer: bins must be at least 1");
  if (low_.size() != high_.size()) throw std::invalid_argument("UniformQuantizer: low and high differ in size");
  for (std::size_t d = 0; d < low_.size(); ++d) {
    if (!(low_[d] <= high_[d])) {
      throw std::invalid_argument("UniformQuantizer: dimension " + std::to_string(d) + " has low > high");
    }
  }
}

UniformQuantizer UniformQuantizer::fitted(std::vector<double> low, std::vector<double> high, int bins) {
  static_cast<void>(UniformQuantizer(low, high, bins));  // throws on bad bounds before any is widened
  const double width = kMinimumFittedSpan / static_cast<double>(bins);
  for (std::size_t d = 0; d < low.size(); ++d) {
    if (high[d] - low[d] >= kMinimumFittedSpan) continue;
    const double centre = 0.5 * (low[d] + high[d]);
    low[d] = centre - (static_cast<double>(bins / 2) + 0.5) * width;
    high[d] = low[d] + kMinimumFittedSpan;
  }
  return {std::move(low), std::move(high), bins};
}

UniformQuantizer UniformQuantizer::fit_quantiles(const Eigen::MatrixXd& samples, double lower, double upper,
                                                 int bins) {
  if (samples.rows() == 0) throw std::invalid_argument("UniformQuantizer::fit_quantiles: no samples");
  std::vector<double> low, high;
  for (Eigen::Index d = 0; d < samples.cols(); ++d) {
    const std::vector<double> column(samples.col(d).data(), samples.col(d).data() + samples.rows());
    low.push_back(quantile(column, lower));
    high.push_back(quantile(column, upper));
  }
  return fitted(std::move(low), std::move(high), bins);
}

double UniformQuantizer::bin_width(std::size_t dimension) const {
  return std::max(high_.at(dimension) - low_.at(dimension), 1e-9) / static_cast<double>(bins_);
}

int UniformQuantizer::encode(double value, std::size_t dimension) const {
  if (!std::isfinite(value)) throw std::invalid_argument("UniformQuantizer: a value to encode is not finite");
  const double bin = std::floor((value - low_.at(dimension)) / bin_width(dimension));
  return static_cast<int>(std::clamp(bin, 0.0, static_cast<double>(bins_ - 1)));
}

double UniformQuantizer::decode(int bin, std::size_t dimension) const {
  if (bin < 0 || bin >= bins_) {
    throw std::out_of_range("UniformQuantizer: bin " + std::to_string(bin) + " outside 0.." + std::to_string(bins_ - 1));
  }
  return low_.at(dimension) + (static_cast<double>(bin) + 0.5) * bin_width(dimension);
}

std::vector<int> UniformQuantizer::encode_rows(const Eigen::MatrixXd& matrix) const {
  if (matrix.cols() != static_cast<Eigen::Index>(dimensions())) {
    throw std::invalid_argument("UniformQuantizer: " + std::to_string(matrix.cols()) + " columns for " +
                                std::to_string(dimensions()) + " dimensions");
  }
  std::vector<int> tokens;
  tokens.reserve(static_cast<std::size_t>(matrix.size()));
  for (Eigen::Index r = 0; r < matrix.rows(); ++r) {
    for (Eigen::Index d = 0; d < matrix.cols(); ++d) tokens.push_back(encode(matrix(r, d), static_cast<std::size_t>(d)));
  }
  return tokens;
}

std::optional<Eigen::MatrixXd> UniformQuantizer::decode_rows(const std::vector<int>& tokens, Eigen::Index rows) const {
  const auto dims = static_cast<Eigen::Index>(dimensions());
  if (static_cast<Eigen::Index>(tokens.size()) != rows * dims) return std::nullopt;
  Eigen::MatrixXd matrix(rows, dims);
  for (Eigen::Index r = 0; r < rows; ++r) {
    for (Eigen::Index d = 0; d < dims; ++d) {
      const int token = tokens[static_cast<std::size_t>(r * dims + d)];
      if (token < 0 || token >= bins_) return std::nullopt;
      matrix(r, d) = decode(token, static_cast<std::size_t>(d));
    }
  }
  return matrix;
}

}  // namespace gambench::action_codecs
