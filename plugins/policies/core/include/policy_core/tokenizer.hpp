// Stage 1 of GAM (paper §3.2): a residual-vector-quantised autoencoder over
// chunk shapes (SAF canonical shapes, or raw chunks for the variants without SAF).
// Each chunk becomes `levels` code indices; the codes label the planner's targets.
#pragma once

#include <gambench/progress.hpp>
#include <torch/torch.h>

namespace gambench::policy_core {

struct TokenizerOptions {
  int64_t horizon = 30;
  int64_t waypoint_dims = 10;
  int64_t levels = 3;
  int64_t codebook_size = 1024;  // K
  int64_t latent_dim = 256;
  int64_t hidden = 256;
  double beta = 1.0;             // commitment weight
  int64_t steps = 1500;
  int64_t batch_size = 256;
  double learning_rate = 1e-3;
  int64_t restart_every = 100;   // dead-code restart period (steps)
};

struct RvqOutput {
  torch::Tensor reconstruction;  // (B, T, D)
  torch::Tensor codes;           // (B, levels) int64
  torch::Tensor commitment;      // scalar: sum over levels of |r - sg(e)|^2
  torch::Tensor codebook;        // scalar: sum over levels of |sg(r) - e|^2
};

struct TokenizerMetrics {
  double reconstruction_mae = 0;        // mean |x - x_hat| over all samples, shape units
  std::vector<double> perplexity;       // per level, exp(entropy of code usage)
  double compression_ratio = 0;         // T*D numbers per `levels` tokens
  int64_t restarted_codes = 0;          // dead codes re-seeded during training
};

struct RvqVaeImpl : torch::nn::Module {
  explicit RvqVaeImpl(const TokenizerOptions& options);

  torch::Tensor encode(const torch::Tensor& shapes);  // (B, T, D) -> (B, latent)
  // Residual quantisation of latents: per level the nearest code of the residual.
  RvqOutput quantize_and_decode(const torch::Tensor& latents);
  RvqOutput forward(const torch::Tensor& shapes) { return quantize_and_decode(encode(shapes)); }
  torch::Tensor codes(const torch::Tensor& shapes);                 // (B, levels), no gradient
  torch::Tensor decode_codes(const torch::Tensor& codes);           // (B, levels) -> (B, T, D)

  TokenizerOptions options;
  torch::nn::Sequential encoder{nullptr}, decoder{nullptr};
  torch::Tensor codebooks;  // (levels, K, latent)
};
TORCH_MODULE(RvqVae);

// Trains on `shapes` (N, T, D): codebooks initialised from encoded samples (k-means++
// style seeding would need all N; random distinct samples are the cheap version),
// codes unused over `restart_every` steps re-seeded from current residuals.
TokenizerMetrics train_tokenizer(RvqVae& model, const torch::Tensor& shapes, std::uint64_t seed, Progress& progress);
TokenizerMetrics evaluate_tokenizer(RvqVae& model, const torch::Tensor& shapes);

}  // namespace gambench::policy_core
