// Chunks with known geometry for the property tests, in double precision.
#pragma once

#include <cmath>
#include <torch/torch.h>

#include "policy_core/rotation.hpp"

namespace gambench::policy_core::test {

inline torch::TensorOptions f64() { return torch::TensorOptions().dtype(torch::kFloat64); }

inline torch::Tensor random_rotations(int64_t n, torch::Generator& generator) {
  // Uniform on SO(3): normalised Gaussian quaternions.
  return quaternion_to_matrix(torch::randn({n, 4}, generator, f64()));
}

// A generic 3-D chunk of T waypoints: a curved, twisting reach with the gripper closing.
inline torch::Tensor curved_chunk(int64_t steps, torch::Generator& generator) {
  const auto t = torch::linspace(0, 1, steps, f64());
  const auto noise = 0.01 * torch::randn({steps, 3}, generator, f64());
  const auto position = torch::stack({0.3 * t, 0.1 * (3.0 * t).sin(), 0.05 * t * t * t}, -1) + noise;
  const auto rotation = torch::stack({0.2 * t, -0.4 * t, 0.9 * t + 0.1}, -1);
  const auto gripper = (1.0 - 2.0 * t).unsqueeze(-1);
  return torch::cat({position, rotation, gripper}, -1).unsqueeze(0);
}

// A straight line (two equal eigenvalues, both zero), with varying speed.
inline torch::Tensor straight_chunk(int64_t steps) {
  const auto t = torch::linspace(0, 1, steps, f64()).pow(2);
  const auto direction = torch::tensor({0.2, -0.1, 0.05}, f64());
  const auto position = t.unsqueeze(-1) * direction + torch::tensor({0.3, 0.0, 0.1}, f64());
  const auto rotation = torch::tensor({0.3, 0.2, -1.0}, f64()).expand({steps, 3});
  return torch::cat({position, rotation, torch::ones({steps, 1}, f64())}, -1).unsqueeze(0);
}

// A planar arc (distinct in-plane eigenvalues, zero normal eigenvalue).
inline torch::Tensor planar_chunk(int64_t steps) {
  const auto a = torch::linspace(0, 2.0, steps, f64());
  const auto position = torch::stack({0.2 * a.cos(), 0.1 * a.sin(), torch::zeros_like(a)}, -1);
  const auto rotation = torch::stack({torch::zeros_like(a), 0.5 * a, torch::zeros_like(a)}, -1);
  return torch::cat({position, rotation, -torch::ones({steps, 1}, f64())}, -1).unsqueeze(0);
}

// A full circle sampled evenly: planar and isotropic in its plane (lambda1 == lambda2).
inline torch::Tensor circle_chunk(int64_t steps) {
  const auto a = torch::arange(steps, f64()) * (2.0 * M_PI / static_cast<double>(steps));
  const auto position = torch::stack({0.1 * a.cos(), 0.1 * a.sin(), torch::zeros_like(a)}, -1);
  const auto rotation = torch::stack({0.1 * a.sin(), torch::zeros_like(a), 0.3 * torch::ones_like(a)}, -1);
  return torch::cat({position, rotation, torch::ones({steps, 1}, f64())}, -1).unsqueeze(0);
}

// No motion at all; only the gripper closes.
inline torch::Tensor stationary_chunk(int64_t steps) {
  const auto position = torch::tensor({0.25, 0.05, 0.12}, f64()).expand({steps, 3});
  const auto rotation = torch::tensor({0.0, 3.0, 0.4}, f64()).expand({steps, 3});
  const auto gripper = torch::linspace(1, -1, steps, f64()).unsqueeze(-1);
  return torch::cat({position, rotation, gripper}, -1).unsqueeze(0);
}

// The chunk moved by a similarity: p -> s R p + t, orientation -> R o orientation.
inline torch::Tensor transform_chunk(const torch::Tensor& chunk, const torch::Tensor& rotation, double scale,
                                     const torch::Tensor& translation) {
  using torch::indexing::Ellipsis;
  using torch::indexing::Slice;
  const auto p = chunk.index({Ellipsis, Slice(0, 3)});
  const auto r = rotvec_to_matrix(chunk.index({Ellipsis, Slice(3, 6)}));
  const auto moved = scale * p.matmul(rotation.transpose(0, 1)) + translation;
  const auto turned = matrix_to_rotvec(rotation.matmul(r));
  return torch::cat({moved, turned, chunk.index({Ellipsis, Slice(6, 7)})}, -1);
}

// Largest difference between rotations given as rotation vectors (chordal, in matrix entries).
inline double rotation_difference(const torch::Tensor& a, const torch::Tensor& b) {
  return (rotvec_to_matrix(a) - rotvec_to_matrix(b)).abs().max().item<double>();
}

}  // namespace gambench::policy_core::test
