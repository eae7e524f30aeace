// small_batched_attention against libtorch's own operators: the same outputs and
// gradients to float tolerance, and the executor's attention equal to
// torch::nn::MultiheadAttention at the same weights, so checkpoints keep their meaning.
#include <gtest/gtest.h>

#include <cmath>

#include "policy_core/small_attention.hpp"

namespace gambench::policy_core {
namespace {

// softmax(Q Kᵀ / sqrt(d)) V with libtorch's operators, in double precision.
torch::Tensor reference_attention(const torch::Tensor& q, const torch::Tensor& k, const torch::Tensor& v) {
  const double scale = 1.0 / std::sqrt(static_cast<double>(q.size(2)));
  return torch::softmax(torch::bmm(q, k.transpose(1, 2)) * scale, 2).bmm(v);
}

struct Inputs {
  torch::Tensor q, k, v;
};

Inputs random_inputs(int64_t n, int64_t t, int64_t d) {
  torch::manual_seed(11);
  return {3 * torch::randn({n, t, d}).requires_grad_(), 3 * torch::randn({n, t, d}).requires_grad_(),
          torch::randn({n, t, d}).requires_grad_()};
}

TEST(SmallAttention, OutputsMatchLibtorchsOperators) {
  const Inputs x = random_inputs(37, 31, 16);
  const auto ours = small_batched_attention(x.q, x.k, x.v);
  const auto reference = reference_attention(x.q.to(torch::kFloat64), x.k.to(torch::kFloat64), x.v.to(torch::kFloat64));
  EXPECT_LT((ours.to(torch::kFloat64) - reference).abs().max().item<double>(), 1e-5);
}

TEST(SmallAttention, GradientsMatchLibtorchsAutograd) {
  const Inputs x = random_inputs(9, 7, 5);
  const auto upstream = torch::randn({9, 7, 5});
  const auto ours = torch::autograd::grad({small_batched_attention(x.q, x.k, x.v)}, {x.q, x.k, x.v}, {upstream});
  const auto q64 = x.q.detach().to(torch::kFloat64).requires_grad_(), k64 = x.k.detach().to(torch::kFloat64).requires_grad_(),
             v64 = x.v.detach().to(torch::kFloat64).requires_grad_();
  const auto reference =
      torch::autograd::grad({reference_attention(q64, k64, v64)}, {q64, k64, v64}, {upstream.to(torch::kFloat64)});
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LT((ours[i].to(torch::kFloat64) - reference[i]).abs().max().item<double>(), 1e-5) << "input " << i;
  }
}

TEST(SmallAttention, AgreesWithMultiheadAttentionAtTheSameWeights) {
  torch::manual_seed(5);
  const int64_t batch = 6, rows = 31, width = 64, heads = 4;
  torch::nn::MultiheadAttention attention(torch::nn::MultiheadAttentionOptions(width, heads));
  const auto h = torch::randn({batch, rows, width});
  const auto sequence_first = h.transpose(0, 1);
  const auto expected = std::get<0>(attention->forward(sequence_first, sequence_first, sequence_first)).transpose(0, 1);
  const auto qkv = torch::nn::functional::linear(h, attention->in_proj_weight, attention->in_proj_bias)
                       .view({batch, rows, 3, heads, width / heads})
                       .permute({2, 0, 3, 1, 4})
                       .reshape({3, batch * heads, rows, width / heads});
  const auto ours = attention->out_proj->forward(small_batched_attention(qkv[0], qkv[1], qkv[2])
                                                     .view({batch, heads, rows, width / heads})
                                                     .transpose(1, 2)
                                                     .reshape({batch, rows, width}));
  EXPECT_LT((ours - expected).abs().max().item<double>(), 1e-5);
}

TEST(SmallAttention, RefusesMismatchedShapesAndOtherTypes) {
  const auto a = torch::zeros({2, 3, 4});
  EXPECT_THROW(small_batched_attention(a, torch::zeros({2, 3, 5}), a), std::invalid_argument);
  EXPECT_THROW(small_batched_attention(a.to(torch::kFloat64), a, a), std::invalid_argument);
  EXPECT_THROW(small_batched_attention(torch::zeros({3, 4}), torch::zeros({3, 4}), torch::zeros({3, 4})),
               std::invalid_argument);
}

}  // namespace
}  // namespace gambench::policy_core
