#include "policy_core/anchor.hpp"

#include <stdexcept>

#include "policy_core/rotation.hpp"

namespace gambench::policy_core {
namespace {

void check_shapes(const torch::Tensor& canonical, const torch::Tensor& sigma, const torch::Tensor& pose) {
  const int64_t batch = canonical.dim() == 3 ? canonical.size(0) : -1;
  if (batch < 0 || canonical.size(2) != kWaypointDims || canonical.size(1) < 1 || pose.dim() != 2 ||
      pose.size(1) != 6 || pose.size(0) != batch || sigma.dim() != 1 || sigma.size(0) != batch) {
    throw std::invalid_argument("anchoring needs canonical shapes (B, T, 7), sigma (B) and poses (B, 6)");
  }
}

// mu that puts canonical waypoint `first` (B, 7) on the pose's position.
torch::Tensor mu_on_pose(const torch::Tensor& first, const torch::Tensor& basis, const torch::Tensor& sigma,
                         const torch::Tensor& pose) {
  const auto offset = torch::matmul(basis, first.narrow(1, 0, 3).unsqueeze(2)).squeeze(2) * sigma.unsqueeze(1);
  return pose.narrow(1, 0, 3) - offset;
}

}  // namespace

SafFrame anchored_frame(const torch::Tensor& canonical, const torch::Tensor& sigma, const torch::Tensor& pose,
                        bool upright) {
  check_shapes(canonical, sigma, pose);
  const auto first = canonical.select(1, 0);
  auto basis =
      torch::matmul(rotvec_to_matrix(pose.narrow(1, 3, 3)), rotvec_to_matrix(first.narrow(1, 3, 3)).transpose(1, 2));
  if (upright) basis = nearest_upright_basis(basis);
  return {mu_on_pose(first, basis, sigma, pose), basis, sigma};
}

SafFrame position_anchored_frame(const torch::Tensor& canonical, const SafFrame& predicted, const torch::Tensor& pose) {
  check_shapes(canonical, predicted.sigma, pose);
  return {mu_on_pose(canonical.select(1, 0), predicted.basis, predicted.sigma, pose), predicted.basis, predicted.sigma};
}

}  // namespace gambench::policy_core
