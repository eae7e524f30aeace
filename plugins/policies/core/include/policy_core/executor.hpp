// GAM's executor (paper §3.3): a small diffusion transformer over the T
// waypoints of a chunk shape, conditioned on (flow time t, h_intent) through
// adaptive layer norm with zero-initialised gates (adaLN-Zero). It predicts the flow
// velocity v of the straight path x_t = (1 - t) x0 + t x1.
#pragma once

#include <torch/torch.h>

namespace gambench::policy_core {

struct ExecutorOptions {
  int64_t horizon = 30;
  int64_t width = 128;
  int64_t heads = 4;
  int64_t blocks = 3;
  int64_t condition_dim = 128;  // width of h_intent
  int64_t waypoint_dims = 10;   // continuous waypoints: position, 6-D rotation, gripper
};

struct DitBlockImpl : torch::nn::Module {
  DitBlockImpl(int64_t width, int64_t heads);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& condition);  // x (B, T, W), condition (B, W)
  torch::nn::LayerNorm norm1{nullptr}, norm2{nullptr};
  torch::nn::MultiheadAttention attention{nullptr};
  torch::nn::Sequential mlp{nullptr};
  torch::nn::Linear modulation{nullptr};  // -> shift, scale, gate for attention and mlp

 private:
  int64_t heads_;
};
TORCH_MODULE(DitBlock);

struct ExecutorImpl : torch::nn::Module {
  explicit ExecutorImpl(const ExecutorOptions& options);
  // x_t (B, T, D), t (B) in [0, 1], h_intent (B, condition_dim) -> velocity (B, T, D).
  torch::Tensor forward(const torch::Tensor& x_t, const torch::Tensor& t, const torch::Tensor& h_intent);
  // `steps` Euler steps of the flow from `noise` (B, T, D) at t = 0 to t = 1.
  torch::Tensor sample(const torch::Tensor& noise, const torch::Tensor& h_intent, int64_t steps);

  ExecutorOptions options;
  torch::nn::Linear input{nullptr}, intent{nullptr}, final_modulation{nullptr}, output{nullptr};
  torch::nn::Sequential time_mlp{nullptr};
  torch::Tensor positions;
  torch::nn::ModuleList blocks{nullptr};
  torch::nn::LayerNorm final_norm{nullptr};
};
TORCH_MODULE(Executor);

}  // namespace gambench::policy_core
