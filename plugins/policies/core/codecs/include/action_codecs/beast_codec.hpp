// BEAST (Zhou et al. 2025): each dimension of a chunk fitted by a clamped uniform
// B-spline (ridge least squares), the gripper by a zero-order one, and the control
// points quantised into uniform bins between bounds fitted on the training chunks.
// Every sequence of the right length with tokens in 0..bins-1 decodes.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <vector>

#include "action_codecs/bspline.hpp"
#include "action_codecs/uniform_quantizer.hpp"

namespace gambench::action_codecs {

struct BeastOptions {
  int control_points = 10;
  int degree = 4;
  int bins = 256;
  double ridge = 1e-4;
  int gripper_dimension = -1;  // fitted by a zero-order spline; -1: none
};

class BeastCodec final {
 public:
  // Throws std::invalid_argument on no chunks or chunks of different shapes.
  static BeastCodec fit(const std::vector<Eigen::MatrixXd>& chunks, const BeastOptions& options);
  BeastCodec(Eigen::Index length, const BeastOptions& options, UniformQuantizer bins);

  Eigen::Index length() const { return length_; }
  // Tokens per chunk: control points x dimensions, control-point-major.
  Eigen::Index tokens_per_chunk() const;
  const UniformQuantizer& quantizer() const { return bins_; }

  // Control points (control_points x dimensions) of a chunk, before quantisation.
  Eigen::MatrixXd control_points(const Eigen::MatrixXd& chunk) const;
  Eigen::MatrixXd curve(const Eigen::MatrixXd& control) const;
  std::vector<int> encode(const Eigen::MatrixXd& chunk) const;
  // Nothing for a sequence of the wrong length or with a token outside 0..bins-1.
  std::optional<Eigen::MatrixXd> decode(const std::vector<int>& tokens) const;

 private:
  Eigen::Index length_;
  BeastOptions options_;
  ClampedBSpline spline_, gripper_spline_;
  UniformQuantizer bins_;
};

}  // namespace gambench::action_codecs
