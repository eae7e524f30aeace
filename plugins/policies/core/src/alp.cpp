#include "policy_core/alp.hpp"

#include <stdexcept>

#include "chunk_shape.hpp"

#include "policy_core/saf.hpp"

namespace gambench::policy_core {
namespace {

using torch::indexing::Ellipsis;
using torch::indexing::Slice;

}  // namespace

torch::Tensor step_lengths(const torch::Tensor& chunks, const ArcLengthMetric& metric) {
  detail::check_waypoints(chunks, "step_lengths", 2);
  const int64_t gripper_index = chunks.size(2) - 1;  // rotation fills 3 .. gripper_index
  const auto delta = chunks.index({Slice(), Slice(1)}) - chunks.index({Slice(), Slice(0, -1)});
  const auto position = delta.index({Ellipsis, Slice(0, 3)}).pow(2).sum(-1);
  const auto rotation = delta.index({Ellipsis, Slice(3, gripper_index)}).pow(2).sum(-1);
  const auto gripper = delta.index({Ellipsis, gripper_index}).pow(2);
  const double w_rot = metric.rotation_weight * metric.rotation_weight;
  const double w_grip = metric.gripper_weight * metric.gripper_weight;
  return (position + w_rot * rotation + w_grip * gripper + metric.epsilon * metric.epsilon).sqrt();
}

torch::Tensor cumulative_arc_length(const torch::Tensor& chunks, const ArcLengthMetric& metric) {
  const auto steps = step_lengths(chunks, metric);
  return torch::cat({torch::zeros({chunks.size(0), 1}, chunks.options()), steps.cumsum(1)}, 1);
}

torch::Tensor interpolate_at_arc_length(const torch::Tensor& path, const torch::Tensor& knots,
                                        const torch::Tensor& queries) {
  if (path.dim() != 3 || knots.dim() != 2 || queries.dim() != 2 || path.size(0) != knots.size(0) ||
      path.size(1) != knots.size(1) || queries.size(0) != path.size(0) || path.size(1) < 2) {
    throw std::invalid_argument("interpolate_at_arc_length: expected path (B, N>=2, D), knots (B, N), queries (B, T); "
                                "got " + c10::str(path.sizes()) + ", " + c10::str(knots.sizes()) + ", " +
                                c10::str(queries.sizes()));
  }
  const int64_t n = path.size(1);
  const auto total = knots.index({Slice(), Slice(n - 1, n)});
  const auto s = torch::minimum(torch::maximum(queries, knots.index({Slice(), Slice(0, 1)})), total);
  // Segment k with knots[k] <= s < knots[k+1]; the last segment takes s == total.
  const auto k = (torch::searchsorted(knots.detach().contiguous(), s.detach().contiguous(), false, true) - 1)
                     .clamp(0, n - 2);
  const auto u0 = knots.gather(1, k);
  const auto u1 = knots.gather(1, k + 1);
  // Knots are strictly increasing in exact arithmetic; the clamp keeps a rounding tie
  // (held waypoints late in a long path) from dividing by zero.
  const auto alpha = ((s - u0) / (u1 - u0).clamp_min(1e-30)).unsqueeze(-1);
  const auto index = k.unsqueeze(-1).expand({-1, -1, path.size(2)});
  const auto p0 = path.gather(1, index);
  const auto p1 = path.gather(1, index + 1);
  return p0 + alpha * (p1 - p0);
}

torch::Tensor alp_target(const torch::Tensor& ground_truth, const torch::Tensor& predicted,
                         const ArcLengthMetric& metric) {
  detail::check_waypoints(ground_truth, "alp_target (ground truth)", 2);
  detail::check_waypoints(predicted, "alp_target (predicted)", 2);
  if (ground_truth.size(0) != predicted.size(0)) {
    throw std::invalid_argument("alp_target: batch sizes differ: " + c10::str(ground_truth.sizes()) + " vs " +
                                c10::str(predicted.sizes()));
  }
  // In double precision: the epsilon steps of held waypoints vanish in float32 sums.
  const auto truth = ground_truth.to(torch::kFloat64), estimate = predicted.to(torch::kFloat64);
  return interpolate_at_arc_length(truth, cumulative_arc_length(truth, metric), cumulative_arc_length(estimate, metric))
      .to(ground_truth.scalar_type());
}

torch::Tensor velocity_loss(const torch::Tensor& predicted, const torch::Tensor& ground_truth,
                            const ArcLengthMetric& metric) {
  detail::check_waypoints(predicted, "velocity_loss (predicted)", 2);
  if (predicted.sizes() != ground_truth.sizes()) {
    throw std::invalid_argument("velocity_loss: shapes differ: " + c10::str(predicted.sizes()) + " vs " +
                                c10::str(ground_truth.sizes()));
  }
  return (step_lengths(predicted, metric) - step_lengths(ground_truth, metric)).pow(2).mean();
}

}  // namespace gambench::policy_core
