// Uniform bins per dimension between fitted bounds: RT-2/OpenVLA's action bins (between
// the 1st and 99th percentiles) and BEAST's control-point bins (between the extremes).
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <vector>

namespace gambench::action_codecs {

// The q-quantile (0..1) of `values`, linearly interpolated between order statistics
// (numpy's default). Throws std::invalid_argument on no values or q outside [0, 1].
double quantile(std::vector<double> values, double q);

// The narrowest span that fitted bounds may have, in the chunk's own units: a
// millimetre, 0.06 degrees of a 6-D rotation entry, a thousandth of the gripper's
// command. A dimension that does not move (three 6-D entries of a top-down grasp that
// only turns about the vertical) is fitted bounds of float noise, 1e-8 to 1e-7 wide;
// quantised between those, the noise spreads over every bin and every DCT coefficient,
// and most of a sequence becomes tokens that mean nothing.
inline constexpr double kMinimumFittedSpan = 1e-3;

class UniformQuantizer final {
 public:
  // `low` and `high` per dimension; a dimension whose bounds meet gets a width of 1e-9
  // so every value still has a bin. Throws std::invalid_argument on bins < 1,
  // mismatched sizes or low > high.
  UniformQuantizer(std::vector<double> low, std::vector<double> high, int bins);
  // Bounds fitted on data: a dimension narrower than kMinimumFittedSpan is widened to it,
  // placed so that its values fall at the centre of bin bins/2 (rounded down), where
  // their noise cannot change their bin. Otherwise as the constructor.
  static UniformQuantizer fitted(std::vector<double> low, std::vector<double> high, int bins);
  // fitted() bounds at the lower and upper quantiles of each column of `samples` (rows
  // are samples).
  static UniformQuantizer fit_quantiles(const Eigen::MatrixXd& samples, double lower, double upper, int bins);

  int bins() const { return bins_; }
  const std::vector<double>& low() const { return low_; }
  const std::vector<double>& high() const { return high_; }
  std::size_t dimensions() const { return low_.size(); }
  double bin_width(std::size_t dimension) const;
  // The bin of `value` in `dimension`, clamped to 0..bins-1 (values outside the bounds
  // take the end bins); throws std::invalid_argument on a value that is not finite.
  int encode(double value, std::size_t dimension) const;
  // The centre of `bin`; throws std::out_of_range outside 0..bins-1.
  double decode(int bin, std::size_t dimension) const;
  // Every value of `matrix` (columns are the dimensions), row-major.
  std::vector<int> encode_rows(const Eigen::MatrixXd& matrix) const;
  // The bin centres of row-major `tokens` as a rows x dimensions matrix; nothing for
  // another number of tokens or a token outside 0..bins-1.
  std::optional<Eigen::MatrixXd> decode_rows(const std::vector<int>& tokens, Eigen::Index rows) const;

 private:
  std::vector<double> low_, high_;
  int bins_;
};

}  // namespace gambench::action_codecs
