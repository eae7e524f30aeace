// Arc-Length Parameterizer (paper §3.3.1) and the velocity loss.
#pragma once

#include <torch/torch.h>

namespace gambench::policy_core {

// The distance between consecutive waypoints that arc length accumulates. Position
// alone would stand still while the arm is still but the wrist turns or the gripper
// closes, and interpolation would divide by zero; so rotation (per radian) and gripper
// (per unit of command) are weighted in, and a tiny epsilon inside the square root
// keeps every step strictly positive and the norm differentiable at zero motion.
struct ArcLengthMetric {
  double rotation_weight = 0.1;
  double gripper_weight = 0.1;
  double epsilon = 1e-8;
};

// Step lengths (B, T-1) and cumulative arc length (B, T), starting at 0.
torch::Tensor step_lengths(const torch::Tensor& chunks, const ArcLengthMetric& metric = {});
torch::Tensor cumulative_arc_length(const torch::Tensor& chunks, const ArcLengthMetric& metric = {});

// Piecewise-linear interpolation of `path` (B, N, D) parameterised by its strictly
// increasing arc lengths `knots` (B, N), at `queries` (B, T), clamped to the path's
// range. Differentiable with respect to queries (and path).
torch::Tensor interpolate_at_arc_length(const torch::Tensor& path, const torch::Tensor& knots,
                                        const torch::Tensor& queries);

// The ALP target: ground truth (B, N, 7) resampled at the predicted chunk's (B, T, 7)
// own cumulative arc lengths; translation, rotation and gripper are interpolated
// independently (componentwise). Gradients flow into `predicted` through its arc length.
torch::Tensor alp_target(const torch::Tensor& ground_truth, const torch::Tensor& predicted,
                         const ArcLengthMetric& metric = {});

// L_vel = mean_i (|pred_i - pred_{i-1}| - |gt_i - gt_{i-1}|)^2 with the same metric,
// averaged over the batch. Zero when every stride matches.
torch::Tensor velocity_loss(const torch::Tensor& predicted, const torch::Tensor& ground_truth,
                            const ArcLengthMetric& metric = {});

}  // namespace gambench::policy_core
