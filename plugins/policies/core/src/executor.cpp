#include "policy_core/executor.hpp"

#include <cmath>

#include "policy_core/small_attention.hpp"

namespace gambench::policy_core {
namespace {

torch::nn::LayerNorm plain_norm(int64_t width) {
  return torch::nn::LayerNorm(torch::nn::LayerNormOptions({width}).elementwise_affine(false).eps(1e-6));
}

torch::nn::Linear zero_linear(int64_t in, int64_t out) {
  torch::nn::Linear layer(in, out);
  torch::NoGradGuard no_grad;
  layer->weight.zero_();
  layer->bias.zero_();
  return layer;
}

// x * (1 + scale) + shift, one pass over x.
torch::Tensor modulate(const torch::Tensor& x, const torch::Tensor& shift, const torch::Tensor& scale) {
  return torch::addcmul(shift.unsqueeze(1), x, 1 + scale.unsqueeze(1));
}

// Sinusoidal features of the flow time, scaled so t in [0, 1] spans many periods.
torch::Tensor time_features(const torch::Tensor& t, int64_t width) {
  const int64_t half = width / 2;
  const auto frequencies = torch::exp(-std::log(10000.0) * torch::arange(half, torch::kFloat32) / half);
  const auto angles = 1000.0 * t.unsqueeze(1) * frequencies.unsqueeze(0);
  return torch::cat({torch::sin(angles), torch::cos(angles)}, 1);
}

// Multi-head self-attention of (B, T, W) rows with the weights of `attention`
// (torch::nn::MultiheadAttention's in- and out-projections, no dropout), the heads'
// products done by small_batched_attention instead of one bmm call per matrix.
torch::Tensor self_attention(torch::nn::MultiheadAttention attention, const torch::Tensor& h, int64_t heads) {
  const int64_t batch = h.size(0), rows = h.size(1), width = h.size(2), head_width = width / heads;
  // (B, T, 3W) -> three (B * heads, T, head_width)
  const auto qkv = torch::nn::functional::linear(h, attention->in_proj_weight, attention->in_proj_bias)
                       .view({batch, rows, 3, heads, head_width})
                       .permute({2, 0, 3, 1, 4})
                       .reshape({3, batch * heads, rows, head_width});
  const auto attended = small_batched_attention(qkv[0], qkv[1], qkv[2]);
  return attention->out_proj->forward(
      attended.view({batch, heads, rows, head_width}).transpose(1, 2).reshape({batch, rows, width}));
}

}  // namespace

DitBlockImpl::DitBlockImpl(int64_t width, int64_t heads) : heads_(heads) {
  norm1 = register_module("norm1", plain_norm(width));
  norm2 = register_module("norm2", plain_norm(width));
  attention = register_module("attention", torch::nn::MultiheadAttention(torch::nn::MultiheadAttentionOptions(width, heads)));
  mlp = register_module("mlp", torch::nn::Sequential(torch::nn::Linear(width, 2 * width), torch::nn::GELU(),
                                                     torch::nn::Linear(2 * width, width)));
  modulation = register_module("modulation", zero_linear(width, 6 * width));
}

torch::Tensor DitBlockImpl::forward(const torch::Tensor& x, const torch::Tensor& condition) {
  const auto m = modulation->forward(torch::silu(condition)).chunk(6, 1);
  const auto attended = self_attention(attention, modulate(norm1->forward(x), m[0], m[1]), heads_);
  auto y = torch::addcmul(x, m[2].unsqueeze(1), attended);
  return torch::addcmul(y, m[5].unsqueeze(1), mlp->forward(modulate(norm2->forward(y), m[3], m[4])));
}

ExecutorImpl::ExecutorImpl(const ExecutorOptions& o) : options(o) {
  input = register_module("input", torch::nn::Linear(o.waypoint_dims, o.width));
  intent = register_module("intent", torch::nn::Linear(o.condition_dim, o.width));
  time_mlp = register_module("time_mlp", torch::nn::Sequential(torch::nn::Linear(o.width, o.width), torch::nn::SiLU(),
                                                               torch::nn::Linear(o.width, o.width)));
  positions = register_parameter("positions", 0.02 * torch::randn({o.horizon, o.width}));
  blocks = register_module("blocks", torch::nn::ModuleList());
  for (int64_t i = 0; i < o.blocks; ++i) blocks->push_back(DitBlock(o.width, o.heads));
  final_norm = register_module("final_norm", plain_norm(o.width));
  final_modulation = register_module("final_modulation", zero_linear(o.width, 2 * o.width));
  output = register_module("output", zero_linear(o.width, o.waypoint_dims));
}

torch::Tensor ExecutorImpl::forward(const torch::Tensor& x_t, const torch::Tensor& t, const torch::Tensor& h_intent) {
  const auto condition = time_mlp->forward(time_features(t, options.width)) + intent->forward(h_intent);
  auto x = input->forward(x_t) + positions;
  for (const auto& block : *blocks) x = block->as<DitBlock>()->forward(x, condition);
  const auto m = final_modulation->forward(torch::silu(condition)).chunk(2, 1);
  return output->forward(modulate(final_norm->forward(x), m[0], m[1]));
}

torch::Tensor ExecutorImpl::sample(const torch::Tensor& noise, const torch::Tensor& h_intent, int64_t steps) {
  auto x = noise;
  const double dt = 1.0 / static_cast<double>(steps);
  for (int64_t k = 0; k < steps; ++k) {
    const auto t = torch::full({noise.size(0)}, static_cast<double>(k) * dt, torch::kFloat32);
    x = x + dt * forward(x, t, h_intent);
  }
  return x;
}

}  // namespace gambench::policy_core
