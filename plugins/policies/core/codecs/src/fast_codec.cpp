#include "action_codecs/fast_codec.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "action_codecs/chunk_rows.hpp"
#include "action_codecs/dct.hpp"
#include "action_codecs/uniform_quantizer.hpp"

namespace gambench::action_codecs {

int FastCodec::coefficient_bound_for(Eigen::Index length, double scale) {
  return static_cast<int>(std::ceil(scale * std::sqrt(static_cast<double>(length))));
}

FastCodec FastCodec::fit(const std::vector<Eigen::MatrixXd>& chunks, const FastOptions& options) {
  const Eigen::Index length = chunks.empty() ? 0 : chunks.front().rows();
  const auto bounds = UniformQuantizer::fit_quantiles(stacked_rows(chunks, "FastCodec"), options.lower_quantile,
                                                      options.upper_quantile, 1);
  std::vector<double> low = bounds.low(), high = bounds.high();
  const int alphabet = 2 * coefficient_bound_for(length, options.scale) + 1;
  const FastCodec unmerged(length, low, high, options.scale, BytePairEncoding(alphabet, {}));
  std::vector<std::vector<int>> symbols;
  for (const auto& chunk : chunks) symbols.push_back(unmerged.coefficients(chunk));
  return {length, std::move(low), std::move(high), options.scale,
          BytePairEncoding::train(symbols, alphabet, options.vocabulary)};
}

FastCodec::FastCodec(Eigen::Index length, std::vector<double> low, std::vector<double> high, double scale,
                     BytePairEncoding bpe)
    : length_(length), low_(std::move(low)), high_(std::move(high)), scale_(scale), bound_(coefficient_bound_for(length, scale)),
      bpe_(std::move(bpe)) {
  if (length_ < 1 || !(scale_ > 0)) throw std::invalid_argument("FastCodec: needs a length and a positive scale");
  if (low_.size() != high_.size() || low_.empty()) throw std::invalid_argument("FastCodec: bounds of mismatched sizes");
  if (bpe_.alphabet() != 2 * bound_ + 1) {
    throw std::invalid_argument("FastCodec: the byte-pair alphabet (" + std::to_string(bpe_.alphabet()) +
                                ") is not the coefficients' (" + std::to_string(2 * bound_ + 1) + ")");
  }
}

Eigen::MatrixXd FastCodec::normalized(const Eigen::MatrixXd& chunk) const {
  Eigen::MatrixXd unit(chunk.rows(), chunk.cols());
  for (Eigen::Index d = 0; d < chunk.cols(); ++d) {
    const double span = std::max(high_[static_cast<std::size_t>(d)] - low_[static_cast<std::size_t>(d)], 1e-9);
    unit.col(d) = ((chunk.col(d).array() - low_[static_cast<std::size_t>(d)]) / span * 2.0 - 1.0).cwiseMax(-1.0).cwiseMin(1.0);
  }
  return unit;
}

Eigen::MatrixXd FastCodec::denormalized(const Eigen::MatrixXd& unit) const {
  Eigen::MatrixXd chunk(unit.rows(), unit.cols());
  for (Eigen::Index d = 0; d < unit.cols(); ++d) {
    const double span = std::max(high_[static_cast<std::size_t>(d)] - low_[static_cast<std::size_t>(d)], 1e-9);
    chunk.col(d) = (unit.col(d).array() + 1.0) / 2.0 * span + low_[static_cast<std::size_t>(d)];
  }
  return chunk;
}

std::vector<int> FastCodec::coefficients(const Eigen::MatrixXd& chunk) const {
  if (chunk.rows() != length_ || chunk.cols() != dimensions()) throw std::invalid_argument("FastCodec: wrong chunk shape");
  if (!chunk.allFinite()) throw std::invalid_argument("FastCodec: a chunk value is not finite");
  const Eigen::MatrixXd scaled = dct(normalized(chunk)) * scale_;
  std::vector<int> flat;
  flat.reserve(static_cast<std::size_t>(scaled.size()));
  for (Eigen::Index k = 0; k < scaled.rows(); ++k) {
    for (Eigen::Index d = 0; d < scaled.cols(); ++d) {
      flat.push_back(std::clamp(static_cast<int>(std::lround(scaled(k, d))), -bound_, bound_) + bound_);
    }
  }
  return flat;
}

Eigen::MatrixXd FastCodec::from_coefficients(const std::vector<int>& coefficients) const {
  if (static_cast<Eigen::Index>(coefficients.size()) != length_ * dimensions()) {
    throw std::invalid_argument("FastCodec: wrong number of coefficients");
  }
  Eigen::MatrixXd scaled(length_, dimensions());
  for (Eigen::Index k = 0; k < length_; ++k) {
    for (Eigen::Index d = 0; d < dimensions(); ++d) {
      scaled(k, d) = static_cast<double>(coefficients[static_cast<std::size_t>(k * dimensions() + d)] - bound_);
    }
  }
  return denormalized(inverse_dct(scaled / scale_).cwiseMax(-1.0).cwiseMin(1.0));
}

std::vector<int> FastCodec::encode(const Eigen::MatrixXd& chunk) const { return bpe_.encode(coefficients(chunk)); }

std::optional<Eigen::MatrixXd> FastCodec::decode(const std::vector<int>& tokens) const {
  const auto symbols = bpe_.decode(tokens);
  if (!symbols || static_cast<Eigen::Index>(symbols->size()) != length_ * dimensions()) return std::nullopt;
  return from_coefficients(*symbols);
}

std::optional<Eigen::MatrixXd> FastCodec::decode_cut_or_padded(const std::vector<int>& tokens) const {
  auto symbols = bpe_.decode(tokens);
  if (!symbols) return std::nullopt;
  symbols->resize(static_cast<std::size_t>(length_ * dimensions()), bound_);  // bound_: a zero coefficient
  return from_coefficients(*symbols);
}

}  // namespace gambench::action_codecs
