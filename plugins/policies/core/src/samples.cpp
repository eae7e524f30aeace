#include "policy_core/samples.hpp"

#include <cmath>
#include <gambench/speed_jitter.hpp>
#include <stdexcept>

#include "policy_core/rotation.hpp"

namespace gambench::policy_core {

torch::Tensor state_features(const Observation& observation) {
  std::vector<float> f;
  const auto& ee = observation.proprio.end_effector;
  for (double v : ee.position) f.push_back(static_cast<float>(v));
  const auto rotation = matrix_to_sixd(rotvec_to_matrix(
      torch::tensor({ee.rotation[0], ee.rotation[1], ee.rotation[2]}, torch::kFloat64)));
  for (int i = 0; i < 6; ++i) f.push_back(static_cast<float>(rotation[i].item<double>()));
  f.push_back(static_cast<float>(observation.proprio.gripper));
  for (const auto& object : observation.objects) {
    for (double v : object.pose.position) f.push_back(static_cast<float>(v));
    const auto r = rotvec_to_matrix(torch::tensor(
        {object.pose.rotation[0], object.pose.rotation[1], object.pose.rotation[2]}, torch::kFloat64));
    const double yaw = std::atan2(r[1][0].item<double>(), r[0][0].item<double>());
    f.push_back(static_cast<float>(std::cos(yaw)));
    f.push_back(static_cast<float>(std::sin(yaw)));
  }
  return torch::tensor(f, torch::kFloat32);
}

SampleSet build_samples(const Dataset& data, int horizon, double jitter_delta, std::mt19937_64& rng) {
  std::vector<torch::Tensor> features, chunks;
  std::uniform_real_distribution<double> beta(-jitter_delta, jitter_delta);
  for (const auto& demo : data.demos) {
    if (demo.actions.size() != demo.observations.size() || demo.actions.empty()) {
      throw std::invalid_argument("demo of task '" + demo.task + "' has " + std::to_string(demo.observations.size()) +
                                  " observations for " + std::to_string(demo.actions.size()) + " actions");
    }
    for (std::size_t t = 0; t < demo.actions.size(); ++t) {
      features.push_back(state_features(demo.observations[t]));
      const double alpha = jitter_delta > 0 ? std::exp(beta(rng)) : 1.0;
      const ActionChunk chunk = resample_chunk(demo.actions, t, static_cast<std::size_t>(horizon), alpha);
      std::vector<float> values;
      for (const auto& a : chunk) {
        for (double v : a.position) values.push_back(static_cast<float>(v));
        for (double v : a.rotation) values.push_back(static_cast<float>(v));
        values.push_back(static_cast<float>(a.gripper));
      }
      chunks.push_back(torch::tensor(values, torch::kFloat32).view({horizon, 7}));
    }
  }
  if (features.empty()) throw std::invalid_argument("the dataset has no demonstration steps");
  const auto width = features.front().size(0);
  for (const auto& f : features) {
    if (f.size(0) != width) throw std::invalid_argument("demonstrations observe different numbers of objects");
  }
  return {torch::stack(features), torch::stack(chunks)};
}

Normalizer Normalizer::fit(const torch::Tensor& data, int64_t keep_last_dims) {
  std::vector<int64_t> reduce;
  for (int64_t d = 0; d < data.dim() - keep_last_dims; ++d) reduce.push_back(d);
  Normalizer n;
  n.mean = data.mean(reduce);
  n.std = data.std(reduce).clamp_min(1e-3);
  return n;
}

}  // namespace gambench::policy_core
