// RT-2/OpenVLA's action tokens: each dimension of each waypoint in one of `bins`
// uniform bins between the dimension's 1st and 99th percentiles over the training
// waypoints. Tokens run waypoint-major: (w0 d0, w0 d1, ..., w1 d0, ...).
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <vector>

#include "action_codecs/uniform_quantizer.hpp"

namespace gambench::action_codecs {

class BinsCodec final {
 public:
  // Throws std::invalid_argument on no chunks or chunks of different shapes.
  static BinsCodec fit(const std::vector<Eigen::MatrixXd>& chunks, int bins, double lower_quantile = 0.01,
                       double upper_quantile = 0.99);
  BinsCodec(Eigen::Index length, UniformQuantizer bins);

  Eigen::Index length() const { return length_; }
  Eigen::Index tokens_per_chunk() const { return length_ * static_cast<Eigen::Index>(bins_.dimensions()); }
  const UniformQuantizer& quantizer() const { return bins_; }

  std::vector<int> encode(const Eigen::MatrixXd& chunk) const;
  // Nothing for a sequence of the wrong length or with a token outside 0..bins-1.
  std::optional<Eigen::MatrixXd> decode(const std::vector<int>& tokens) const;

 private:
  Eigen::Index length_;
  UniformQuantizer bins_;
};

}  // namespace gambench::action_codecs
