#include "policy_core/small_attention.hpp"

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>

namespace gambench::policy_core {
namespace {

using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using ConstMap = Eigen::Map<const Matrix>;
using Map = Eigen::Map<Matrix>;

// Runs body(n) for every matrix n of the batch on libtorch's intra-op threads.
template <typename Body>
void for_each_matrix(int64_t count, const Body& body) {
  at::parallel_for(0, count, 16, [&](int64_t begin, int64_t end) {
    for (int64_t n = begin; n < end; ++n) body(n);
  });
}

class SmallAttention final : public torch::autograd::Function<SmallAttention> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* context, const torch::Tensor& q_in,
                               const torch::Tensor& k_in, const torch::Tensor& v_in) {
    const auto q = q_in.contiguous(), k = k_in.contiguous(), v = v_in.contiguous();
    const int64_t n = q.size(0), t = q.size(1), d = q.size(2);
    const float scale = 1.0f / std::sqrt(static_cast<float>(d));
    auto probabilities = torch::empty({n, t, t}, q.options());
    auto out = torch::empty({n, t, d}, q.options());
    const float *qp = q.data_ptr<float>(), *kp = k.data_ptr<float>(), *vp = v.data_ptr<float>();
    float *ap = probabilities.data_ptr<float>(), *op = out.data_ptr<float>();
    for_each_matrix(n, [&](int64_t i) {
      const ConstMap qi(qp + i * t * d, t, d), ki(kp + i * t * d, t, d), vi(vp + i * t * d, t, d);
      Map a(ap + i * t * t, t, t);
      a.noalias() = (qi * ki.transpose()) * scale;
      // Row-wise softmax, shifted by each row's maximum.
      for (int64_t r = 0; r < t; ++r) {
        auto row = a.row(r);
        row = (row.array() - row.maxCoeff()).exp();
        row /= row.sum();
      }
      Map(op + i * t * d, t, d).noalias() = a * vi;
    });
    context->save_for_backward({q, k, v, probabilities});
    return out;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* context,
                                                 torch::autograd::variable_list grad_outputs) {
    const auto saved = context->get_saved_variables();
    const auto &q = saved[0], &k = saved[1], &v = saved[2], &probabilities = saved[3];
    const auto grad_out = grad_outputs[0].contiguous();
    const int64_t n = q.size(0), t = q.size(1), d = q.size(2);
    const float scale = 1.0f / std::sqrt(static_cast<float>(d));
    auto grad_q = torch::empty_like(q), grad_k = torch::empty_like(k), grad_v = torch::empty_like(v);
    const float *qp = q.data_ptr<float>(), *kp = k.data_ptr<float>(), *vp = v.data_ptr<float>(),
                *ap = probabilities.data_ptr<float>(), *gp = grad_out.data_ptr<float>();
    float *gq = grad_q.data_ptr<float>(), *gk = grad_k.data_ptr<float>(), *gv = grad_v.data_ptr<float>();
    for_each_matrix(n, [&](int64_t i) {
      const ConstMap qi(qp + i * t * d, t, d), ki(kp + i * t * d, t, d), vi(vp + i * t * d, t, d),
          a(ap + i * t * t, t, t), go(gp + i * t * d, t, d);
      Map(gv + i * t * d, t, d).noalias() = a.transpose() * go;
      // Through the softmax: dS = A ∘ (dA − rowsum(dA ∘ A)), then the scale.
      Matrix ds = go * vi.transpose();
      const Eigen::VectorXf row_dot = (ds.array() * a.array()).rowwise().sum();
      ds = (a.array() * (ds.array().colwise() - row_dot.array())) * scale;
      Map(gq + i * t * d, t, d).noalias() = ds * ki;
      Map(gk + i * t * d, t, d).noalias() = ds.transpose() * qi;
    });
    return {grad_q, grad_k, grad_v};
  }
};

}  // namespace

torch::Tensor small_batched_attention(const torch::Tensor& q, const torch::Tensor& k, const torch::Tensor& v) {
  if (q.dim() != 3 || k.sizes() != q.sizes() || v.sizes() != q.sizes() || q.scalar_type() != torch::kFloat32 ||
      k.scalar_type() != torch::kFloat32 || v.scalar_type() != torch::kFloat32) {
    throw std::invalid_argument("small_batched_attention: Q, K and V must be float32 tensors of one (N, T, d) shape");
  }
  return SmallAttention::apply(q, k, v);
}

}  // namespace gambench::policy_core
