#include "policy_core/tokenizer.hpp"

#include <chrono>
#include <cmath>

#include "policy_core/saf.hpp"

namespace gambench::policy_core {
namespace {

torch::nn::Sequential mlp(int64_t in, int64_t hidden, int64_t out) {
  return torch::nn::Sequential(torch::nn::Linear(in, hidden), torch::nn::GELU(), torch::nn::Linear(hidden, hidden),
                               torch::nn::GELU(), torch::nn::Linear(hidden, out));
}

// Index of the nearest code (squared Euclidean) for each row of r.
torch::Tensor nearest(const torch::Tensor& r, const torch::Tensor& codebook) {
  const auto distance = r.pow(2).sum(1, true) - 2 * r.matmul(codebook.t()) + codebook.pow(2).sum(1).unsqueeze(0);
  return distance.argmin(1);
}

double perplexity(const torch::Tensor& codes, int64_t k) {
  const auto counts = torch::bincount(codes, {}, k).to(torch::kFloat64);
  const auto p = counts / counts.sum();
  const auto entropy = -(p * torch::log(p.clamp_min(1e-300))).sum();
  return std::exp(entropy.item<double>());
}

}  // namespace

RvqVaeImpl::RvqVaeImpl(const TokenizerOptions& o) : options(o) {
  encoder = register_module("encoder", mlp(o.horizon * o.waypoint_dims, o.hidden, o.latent_dim));
  decoder = register_module("decoder", mlp(o.latent_dim, o.hidden, o.horizon * o.waypoint_dims));
  codebooks = register_parameter("codebooks", torch::randn({o.levels, o.codebook_size, o.latent_dim}));
}

torch::Tensor RvqVaeImpl::encode(const torch::Tensor& shapes) { return encoder->forward(shapes.flatten(1)); }

RvqOutput RvqVaeImpl::quantize_and_decode(const torch::Tensor& latents) {
  RvqOutput out;
  auto residual = latents;
  auto quantized = torch::zeros_like(latents);
  out.commitment = torch::zeros({});
  out.codebook = torch::zeros({});
  std::vector<torch::Tensor> indices;
  for (int64_t level = 0; level < options.levels; ++level) {
    const auto codebook = codebooks[level];
    const auto index = nearest(residual.detach(), codebook.detach());
    const auto code = codebook.index_select(0, index);
    out.codebook = out.codebook + torch::mse_loss(code, residual.detach());
    out.commitment = out.commitment + torch::mse_loss(residual, code.detach());
    quantized = quantized + code;
    residual = residual - code.detach();
    indices.push_back(index);
  }
  out.codes = torch::stack(indices, 1);
  // Straight-through: the decoder sees the quantised latent, gradients reach the encoder.
  const auto straight = latents + (quantized - latents).detach();
  out.reconstruction = decoder->forward(straight).view({latents.size(0), options.horizon, options.waypoint_dims});
  return out;
}

torch::Tensor RvqVaeImpl::codes(const torch::Tensor& shapes) {
  torch::NoGradGuard no_grad;
  return forward(shapes).codes;
}

torch::Tensor RvqVaeImpl::decode_codes(const torch::Tensor& codes) {
  torch::NoGradGuard no_grad;
  auto latent = torch::zeros({codes.size(0), options.latent_dim});
  for (int64_t level = 0; level < options.levels; ++level) {
    latent = latent + codebooks[level].index_select(0, codes.select(1, level));
  }
  return decoder->forward(latent).view({codes.size(0), options.horizon, options.waypoint_dims});
}

TokenizerMetrics train_tokenizer(RvqVae& model, const torch::Tensor& shapes, std::uint64_t seed, Progress& progress) {
  const TokenizerOptions& o = model->options;
  auto generator = at::detail::createCPUGenerator(seed);
  const int64_t n = shapes.size(0);
  TokenizerMetrics metrics;
  {
    // Seed every level's codebook with residuals of real (encoded) samples, so no code
    // starts far from the data and dies before it is ever chosen.
    torch::NoGradGuard no_grad;
    auto residual = model->encode(shapes);
    for (int64_t level = 0; level < o.levels; ++level) {
      const auto pick = torch::randint(n, {o.codebook_size}, generator, torch::kLong);
      const auto seeds = residual.index_select(0, pick);
      model->codebooks[level].copy_(seeds + 1e-3 * torch::randn(seeds.sizes(), generator, torch::kFloat32));
      residual = residual - model->codebooks[level].index_select(0, nearest(residual, model->codebooks[level]));
    }
  }
  torch::optim::Adam optimizer(model->parameters(), torch::optim::AdamOptions(o.learning_rate));
  auto usage = torch::zeros({o.levels, o.codebook_size}, torch::kLong);
  const auto start = std::chrono::steady_clock::now();
  model->train();
  for (int64_t step = 1; step <= o.steps && !progress.stop_requested(); ++step) {
    const auto index = torch::randint(n, {std::min(o.batch_size, n)}, generator, torch::kLong);
    const auto batch = shapes.index_select(0, index);
    const auto latents = model->encode(batch);
    const RvqOutput out = model->quantize_and_decode(latents);
    const auto reconstruction = torch::mse_loss(out.reconstruction, batch);
    const auto loss = reconstruction + out.codebook + o.beta * out.commitment;
    optimizer.zero_grad();
    loss.backward();
    optimizer.step();
    for (int64_t level = 0; level < o.levels; ++level) {
      usage[level].index_add_(0, out.codes.select(1, level), torch::ones({out.codes.size(0)}, torch::kLong));
    }
    if (step % o.restart_every == 0 && step < o.steps) {
      // Dead codes restart at residuals of this batch: they then win those samples.
      torch::NoGradGuard no_grad;
      auto residual = model->encode(batch);
      for (int64_t level = 0; level < o.levels; ++level) {
        const auto dead = (usage[level] == 0).nonzero().flatten();
        if (dead.numel() > 0) {
          const auto pick = torch::randint(batch.size(0), {dead.numel()}, generator, torch::kLong);
          model->codebooks[level].index_copy_(0, dead, residual.index_select(0, pick));
          metrics.restarted_codes += dead.numel();
        }
        residual = residual - model->codebooks[level].index_select(0, nearest(residual, model->codebooks[level]));
      }
      usage.zero_();
    }
    if (step % 50 == 0 || step == o.steps) {
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      progress.report({"tokenizer", step, o.steps, static_cast<double>(step * batch.size(0)) / seconds,
                       {{"recon", reconstruction.item<double>()}, {"commit", out.commitment.item<double>()}}});
    }
  }
  model->eval();
  const TokenizerMetrics evaluated = evaluate_tokenizer(model, shapes);
  metrics.reconstruction_mae = evaluated.reconstruction_mae;
  metrics.perplexity = evaluated.perplexity;
  metrics.compression_ratio = evaluated.compression_ratio;
  return metrics;
}

TokenizerMetrics evaluate_tokenizer(RvqVae& model, const torch::Tensor& shapes) {
  torch::NoGradGuard no_grad;
  const RvqOutput out = model->forward(shapes);
  TokenizerMetrics metrics;
  metrics.reconstruction_mae = (out.reconstruction - shapes).abs().mean().item<double>();
  for (int64_t level = 0; level < model->options.levels; ++level) {
    metrics.perplexity.push_back(perplexity(out.codes.select(1, level), model->options.codebook_size));
  }
  metrics.compression_ratio = static_cast<double>(model->options.horizon * kWaypointDims) / static_cast<double>(model->options.levels);
  return metrics;
}

}  // namespace gambench::policy_core
