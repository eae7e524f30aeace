// Training samples from demonstrations: for every step, the state observation and
// the next `horizon` absolute waypoints (held at the demo's end), optionally re-timed
// by speed jitter (DESIGN 5); and the normalisation statistics saved with a model.
#pragma once

#include <gambench/dataset.hpp>
#include <random>
#include <torch/torch.h>

namespace gambench::policy_core {

// End effector (position 3, rotation 6-D 6), gripper (1), each object (position 3,
// yaw as cos/sin 2): 10 + 5 per object.
torch::Tensor state_features(const Observation& observation);  // (F) float32

struct SampleSet {
  torch::Tensor features;  // (N, F)
  torch::Tensor chunks;    // (N, horizon, 7) absolute waypoints
};

// Every step of every demo; jitter delta > 0 draws beta ~ U[-delta, delta] per sample
// and resamples the chunk at alpha = e^beta from `rng`.
SampleSet build_samples(const Dataset& data, int horizon, double jitter_delta, std::mt19937_64& rng);

struct Normalizer {
  torch::Tensor mean, std;  // broadcastable to the data; std floored
  static Normalizer fit(const torch::Tensor& data, int64_t keep_last_dims);
  torch::Tensor apply(const torch::Tensor& x) const { return (x - mean) / std; }
  torch::Tensor invert(const torch::Tensor& x) const { return x * std + mean; }
};

}  // namespace gambench::policy_core
