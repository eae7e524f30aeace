// Rotation conversions on batched libtorch tensors (any leading shape, last dims as
// noted). Quaternions are (w, x, y, z). Every function is differentiable and stays
// finite near angle 0 and angle pi.
#pragma once

#include <torch/torch.h>

namespace gambench::policy_core {

torch::Tensor rotvec_to_matrix(const torch::Tensor& rotvec);        // (..., 3) -> (..., 3, 3)
torch::Tensor matrix_to_rotvec(const torch::Tensor& matrix);        // (..., 3, 3) -> (..., 3), angle in [0, pi]
torch::Tensor matrix_to_quaternion(const torch::Tensor& matrix);    // (..., 3, 3) -> (..., 4), w >= 0
torch::Tensor quaternion_to_matrix(const torch::Tensor& quaternion);// (..., 4) -> (..., 3, 3), normalises
torch::Tensor rotvec_to_quaternion(const torch::Tensor& rotvec);    // (..., 3) -> (..., 4)
torch::Tensor quaternion_to_rotvec(const torch::Tensor& quaternion);// (..., 4) -> (..., 3)

// The continuous 6-D representation (Zhou et al.): the first two columns of R.
torch::Tensor matrix_to_sixd(const torch::Tensor& matrix);          // (..., 3, 3) -> (..., 6)
// Gram-Schmidt back to a proper rotation (det +1) from any two independent vectors.
torch::Tensor sixd_to_matrix(const torch::Tensor& sixd);            // (..., 6) -> (..., 3, 3)

// a then b in the body frame: R = Ra * Rb.
torch::Tensor compose(const torch::Tensor& a, const torch::Tensor& b);

}  // namespace gambench::policy_core
