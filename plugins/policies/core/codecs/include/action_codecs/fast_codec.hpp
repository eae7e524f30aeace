// FAST (Pertsch et al. 2025): a chunk's dimensions scaled by their 1st and 99th
// percentiles onto [-1, 1], an orthonormal DCT along time, the coefficients times a
// scale and rounded, flattened low frequencies first with the dimensions interleaved,
// then compressed by byte-pair encoding.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <vector>

#include "action_codecs/bpe.hpp"

namespace gambench::action_codecs {

struct FastOptions {
  double scale = 10.0;  // multiplies the DCT coefficients before rounding
  int vocabulary = 1024;
  double lower_quantile = 0.01, upper_quantile = 0.99;
};

class FastCodec final {
 public:
  // Bounds and byte-pair merges fitted on `chunks` (each length x dimensions, all of one
  // shape); no dimension's bounds are narrower than kMinimumFittedSpan, so one that does
  // not move has all its coefficients zero. Throws std::invalid_argument on no chunks, mixed shapes, or a vocabulary
  // smaller than the coefficients' alphabet.
  static FastCodec fit(const std::vector<Eigen::MatrixXd>& chunks, const FastOptions& options);
  FastCodec(Eigen::Index length, std::vector<double> low, std::vector<double> high, double scale,
            BytePairEncoding bpe);

  Eigen::Index length() const { return length_; }
  Eigen::Index dimensions() const { return static_cast<Eigen::Index>(low_.size()); }
  // Every rounded coefficient lies in [-bound, bound]: |DCT x|_k <= |x|_2 <= sqrt(length)
  // for x in [-1, 1], times the scale.
  int coefficient_bound() const { return bound_; }
  static int coefficient_bound_for(Eigen::Index length, double scale);
  const BytePairEncoding& bpe() const { return bpe_; }
  const std::vector<double>& low() const { return low_; }
  const std::vector<double>& high() const { return high_; }

  // The chunk on [-1, 1] (clipped), and back.
  Eigen::MatrixXd normalized(const Eigen::MatrixXd& chunk) const;
  Eigen::MatrixXd denormalized(const Eigen::MatrixXd& unit) const;
  // The rounded, scaled coefficients as byte-pair symbols (coefficient + bound),
  // frequency-major: (k0 d0, k0 d1, ..., k1 d0, ...). Throws std::invalid_argument on
  // a chunk of another shape or with a value that is not finite.
  std::vector<int> coefficients(const Eigen::MatrixXd& chunk) const;
  // The chunk of such symbols; the curve is clipped to the fitted bounds.
  Eigen::MatrixXd from_coefficients(const std::vector<int>& symbols) const;

  std::vector<int> encode(const Eigen::MatrixXd& chunk) const;
  // Nothing when the tokens do not decode to exactly length x dimensions coefficients
  // (FAST's invalid sequence; its reference decoder returns zeros instead).
  std::optional<Eigen::MatrixXd> decode(const std::vector<int>& tokens) const;
  // An invalid sequence's chunk all the same: its coefficients cut to, or padded with
  // zeros up to, length x dimensions. They run low frequencies first, so this keeps
  // what the sequence says of the chunk's coarse shape. Nothing for a token outside
  // the vocabulary.
  std::optional<Eigen::MatrixXd> decode_cut_or_padded(const std::vector<int>& tokens) const;

 private:
  Eigen::Index length_;
  std::vector<double> low_, high_;
  double scale_;
  int bound_;
  BytePairEncoding bpe_;
};

}  // namespace gambench::action_codecs
