#include "action_codecs/beast_codec.hpp"

#include "action_codecs/chunk_rows.hpp"

#include <stdexcept>

namespace gambench::action_codecs {

BeastCodec BeastCodec::fit(const std::vector<Eigen::MatrixXd>& chunks, const BeastOptions& options) {
  check_same_shape(chunks, "BeastCodec");
  const Eigen::Index length = chunks.front().rows(), dims = chunks.front().cols();
  // Bounds first: an unquantised codec gives each chunk's control points.
  const BeastCodec unbounded(length, options,
                             UniformQuantizer(std::vector<double>(static_cast<std::size_t>(dims), 0.0),
                                              std::vector<double>(static_cast<std::size_t>(dims), 0.0), options.bins));
  std::vector<double> low(static_cast<std::size_t>(dims), 0.0), high(static_cast<std::size_t>(dims), 0.0);
  for (std::size_t c = 0; c < chunks.size(); ++c) {
    const Eigen::MatrixXd control = unbounded.control_points(chunks[c]);
    for (Eigen::Index d = 0; d < dims; ++d) {
      const auto i = static_cast<std::size_t>(d);
      low[i] = c == 0 ? control.col(d).minCoeff() : std::min(low[i], control.col(d).minCoeff());
      high[i] = c == 0 ? control.col(d).maxCoeff() : std::max(high[i], control.col(d).maxCoeff());
    }
  }
  return {length, options, UniformQuantizer::fitted(std::move(low), std::move(high), options.bins)};
}

BeastCodec::BeastCodec(Eigen::Index length, const BeastOptions& options, UniformQuantizer bins)
    : length_(length),
      options_(options),
      spline_(options.control_points, options.degree),
      gripper_spline_(options.control_points, 0),
      bins_(std::move(bins)) {
  if (length_ < 1) throw std::invalid_argument("BeastCodec: needs a chunk length");
  if (options_.gripper_dimension >= static_cast<int>(bins_.dimensions())) {
    throw std::invalid_argument("BeastCodec: the gripper dimension lies outside the chunk");
  }
}

Eigen::Index BeastCodec::tokens_per_chunk() const {
  return options_.control_points * static_cast<Eigen::Index>(bins_.dimensions());
}

Eigen::MatrixXd BeastCodec::control_points(const Eigen::MatrixXd& chunk) const {
  if (chunk.rows() != length_ || chunk.cols() != static_cast<Eigen::Index>(bins_.dimensions())) {
    throw std::invalid_argument("BeastCodec: wrong chunk shape");
  }
  if (!chunk.allFinite()) throw std::invalid_argument("BeastCodec: a chunk value is not finite");
  Eigen::MatrixXd control = spline_.fit(chunk, options_.ridge);
  if (options_.gripper_dimension >= 0) {
    control.col(options_.gripper_dimension) = gripper_spline_.fit(chunk.col(options_.gripper_dimension), options_.ridge);
  }
  return control;
}

Eigen::MatrixXd BeastCodec::curve(const Eigen::MatrixXd& control) const {
  Eigen::MatrixXd chunk = spline_.evaluate(control, length_);
  if (options_.gripper_dimension >= 0) {
    chunk.col(options_.gripper_dimension) = gripper_spline_.evaluate(control.col(options_.gripper_dimension), length_);
  }
  return chunk;
}

std::vector<int> BeastCodec::encode(const Eigen::MatrixXd& chunk) const { return bins_.encode_rows(control_points(chunk)); }

std::optional<Eigen::MatrixXd> BeastCodec::decode(const std::vector<int>& tokens) const {
  const auto control = bins_.decode_rows(tokens, options_.control_points);
  if (!control) return std::nullopt;
  return curve(*control);
}

}  // namespace gambench::action_codecs
