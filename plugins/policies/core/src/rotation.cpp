#include "policy_core/rotation.hpp"

namespace gambench::policy_core {
namespace {

using torch::indexing::Ellipsis;
using torch::indexing::Slice;

// Below this angle the closed forms lose precision and Taylor series take over.
constexpr double kSmallAngle = 1e-4;

torch::Tensor skew(const torch::Tensor& v) {
  const auto x = v.select(-1, 0), y = v.select(-1, 1), z = v.select(-1, 2);
  const auto zero = torch::zeros_like(x);
  return torch::stack({torch::stack({zero, -z, y}, -1), torch::stack({z, zero, -x}, -1),
                       torch::stack({-y, x, zero}, -1)},
                      -2);
}

}  // namespace

torch::Tensor rotvec_to_matrix(const torch::Tensor& rotvec) {
  const auto theta2 = (rotvec * rotvec).sum(-1, true);
  const auto small = theta2 < kSmallAngle * kSmallAngle;
  // Substitute 1 where theta is small so the unused branch has no 0/0 (NaN gradients).
  const auto safe_theta2 = torch::where(small, torch::ones_like(theta2), theta2);
  const auto safe_theta = safe_theta2.sqrt();
  const auto a = torch::where(small, 1.0 - theta2 / 6.0, safe_theta.sin() / safe_theta);
  const auto b = torch::where(small, 0.5 - theta2 / 24.0, (1.0 - safe_theta.cos()) / safe_theta2);
  const auto k = skew(rotvec);
  auto eye = torch::eye(3, rotvec.options()).expand(k.sizes());
  return eye + a.unsqueeze(-1) * k + b.unsqueeze(-1) * k.matmul(k);
}

torch::Tensor matrix_to_quaternion(const torch::Tensor& m) {
  const auto m00 = m.index({Ellipsis, 0, 0}), m01 = m.index({Ellipsis, 0, 1}), m02 = m.index({Ellipsis, 0, 2});
  const auto m10 = m.index({Ellipsis, 1, 0}), m11 = m.index({Ellipsis, 1, 1}), m12 = m.index({Ellipsis, 1, 2});
  const auto m20 = m.index({Ellipsis, 2, 0}), m21 = m.index({Ellipsis, 2, 1}), m22 = m.index({Ellipsis, 2, 2});
  // Four candidate quaternions, each well conditioned where its leading term is large
  // (Shepperd's method); pick the one with the largest leading term.
  const auto lead = torch::stack({1.0 + m00 + m11 + m22, 1.0 + m00 - m11 - m22, 1.0 - m00 + m11 - m22,
                                  1.0 - m00 - m11 + m22},
                                 -1)
                        .clamp_min(0.0);
  const auto candidates = torch::stack(
      {torch::stack({lead.select(-1, 0), m21 - m12, m02 - m20, m10 - m01}, -1),
       torch::stack({m21 - m12, lead.select(-1, 1), m10 + m01, m02 + m20}, -1),
       torch::stack({m02 - m20, m10 + m01, lead.select(-1, 2), m12 + m21}, -1),
       torch::stack({m10 - m01, m20 + m02, m21 + m12, lead.select(-1, 3)}, -1)},
      -2);
  // Candidate i is 2*sqrt(lead_i) * q; clamp keeps unused candidates finite.
  const auto scaled = candidates / (2.0 * lead.clamp_min(0.01).sqrt()).unsqueeze(-1);
  const auto index = lead.argmax(-1, true).unsqueeze(-1);
  std::vector<int64_t> expanded(scaled.sizes().begin(), scaled.sizes().end());
  expanded[expanded.size() - 2] = 1;
  auto q = scaled.gather(-2, index.expand(expanded)).squeeze(-2);
  q = q / q.norm(2, -1, true);
  // w >= 0: q and -q are the same rotation; this makes the choice unique.
  return torch::where(q.index({Ellipsis, Slice(0, 1)}) < 0, -q, q);
}

torch::Tensor quaternion_to_matrix(const torch::Tensor& quaternion) {
  const auto q = quaternion / quaternion.norm(2, -1, true);
  const auto w = q.select(-1, 0), x = q.select(-1, 1), y = q.select(-1, 2), z = q.select(-1, 3);
  return torch::stack({torch::stack({1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)}, -1),
                       torch::stack({2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)}, -1),
                       torch::stack({2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}, -1)},
                      -2);
}

torch::Tensor rotvec_to_quaternion(const torch::Tensor& rotvec) {
  const auto theta2 = (rotvec * rotvec).sum(-1, true);
  const auto small = theta2 < kSmallAngle * kSmallAngle;
  const auto safe_theta = torch::where(small, torch::ones_like(theta2), theta2).sqrt();
  const auto half_sinc = torch::where(small, 0.5 - theta2 / 48.0, (safe_theta / 2).sin() / safe_theta);
  const auto w = torch::where(small, 1.0 - theta2 / 8.0, (safe_theta / 2).cos());
  return torch::cat({w, half_sinc * rotvec}, -1);
}

torch::Tensor quaternion_to_rotvec(const torch::Tensor& quaternion) {
  auto q = quaternion / quaternion.norm(2, -1, true);
  q = torch::where(q.index({Ellipsis, Slice(0, 1)}) < 0, -q, q);  // angle in [0, pi]
  const auto w = q.index({Ellipsis, Slice(0, 1)});
  const auto v = q.index({Ellipsis, Slice(1, 4)});
  const auto n2 = (v * v).sum(-1, true);
  const auto small = n2 < kSmallAngle * kSmallAngle;
  const auto safe_n = torch::where(small, torch::ones_like(n2), n2).sqrt();
  // angle = 2 atan2(|v|, w); rotvec = angle * v / |v|. Near 0: 2/w * (1 - |v|^2 / (3 w^2)).
  const auto factor = torch::where(small, 2.0 / w * (1.0 - n2 / (3.0 * w * w)), 2.0 * torch::atan2(safe_n, w) / safe_n);
  return factor * v;
}

torch::Tensor matrix_to_rotvec(const torch::Tensor& matrix) {
  return quaternion_to_rotvec(matrix_to_quaternion(matrix));
}

torch::Tensor matrix_to_sixd(const torch::Tensor& matrix) {
  return torch::cat({matrix.index({Ellipsis, Slice(), 0}), matrix.index({Ellipsis, Slice(), 1})}, -1);
}

torch::Tensor sixd_to_matrix(const torch::Tensor& sixd) {
  const auto a1 = sixd.index({Ellipsis, Slice(0, 3)});
  const auto a2 = sixd.index({Ellipsis, Slice(3, 6)});
  const auto b1 = a1 / a1.norm(2, -1, true).clamp_min(1e-12);
  auto b2 = a2 - (b1 * a2).sum(-1, true) * b1;
  b2 = b2 / b2.norm(2, -1, true).clamp_min(1e-12);
  const auto b3 = torch::cross(b1, b2, -1);
  return torch::stack({b1, b2, b3}, -1);
}

torch::Tensor compose(const torch::Tensor& a, const torch::Tensor& b) { return a.matmul(b); }

}  // namespace gambench::policy_core
