#include "action_codecs/bins_codec.hpp"

#include "action_codecs/chunk_rows.hpp"

#include <stdexcept>

namespace gambench::action_codecs {

BinsCodec BinsCodec::fit(const std::vector<Eigen::MatrixXd>& chunks, int bins, double lower_quantile,
                         double upper_quantile) {
  const Eigen::MatrixXd waypoints = stacked_rows(chunks, "BinsCodec");
  return {chunks.front().rows(), UniformQuantizer::fit_quantiles(waypoints, lower_quantile, upper_quantile, bins)};
}

BinsCodec::BinsCodec(Eigen::Index length, UniformQuantizer bins) : length_(length), bins_(std::move(bins)) {
  if (length_ < 1) throw std::invalid_argument("BinsCodec: needs a chunk length");
}

std::vector<int> BinsCodec::encode(const Eigen::MatrixXd& chunk) const {
  if (chunk.rows() != length_) throw std::invalid_argument("BinsCodec: wrong chunk length");
  return bins_.encode_rows(chunk);
}

std::optional<Eigen::MatrixXd> BinsCodec::decode(const std::vector<int>& tokens) const {
  return bins_.decode_rows(tokens, length_);
}

}  // namespace gambench::action_codecs
