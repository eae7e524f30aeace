#include "evaluation/temporal_ensemble.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace gambench::host {
namespace {

using Quaternion = std::array<double, 4>;  // w, x, y, z

Quaternion quaternion_of(const Vec3& v) {
  const double angle = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (angle < 1e-12) return {1, 0.5 * v[0], 0.5 * v[1], 0.5 * v[2]};
  const double s = std::sin(0.5 * angle) / angle;
  return {std::cos(0.5 * angle), s * v[0], s * v[1], s * v[2]};
}

Vec3 rotation_vector_of(Quaternion q) {
  if (q[0] < 0) q = {-q[0], -q[1], -q[2], -q[3]};  // the shorter way round
  const double sine = std::sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (sine < 1e-12) return {2 * q[1], 2 * q[2], 2 * q[3]};
  const double scale = 2 * std::atan2(sine, q[0]) / sine;
  return {scale * q[1], scale * q[2], scale * q[3]};
}

}  // namespace

Vec3 mean_rotation(const std::vector<Vec3>& rotations, const std::vector<double>& weights) {
  Quaternion sum{0, 0, 0, 0};
  Quaternion first{};
  for (std::size_t k = 0; k < rotations.size(); ++k) {
    Quaternion q = quaternion_of(rotations[k]);
    if (k == 0) first = q;
    const double dot = q[0] * first[0] + q[1] * first[1] + q[2] * first[2] + q[3] * first[3];
    const double w = dot < 0 ? -weights[k] : weights[k];
    for (int c = 0; c < 4; ++c) sum[static_cast<std::size_t>(c)] += w * q[static_cast<std::size_t>(c)];
  }
  const double norm = std::sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2] + sum[3] * sum[3]);
  for (double& c : sum) c /= norm;
  return rotation_vector_of(sum);
}

TemporalEnsemble::TemporalEnsemble(double m) : m_(m) {
  if (!(m >= 0) || !std::isfinite(m)) throw std::invalid_argument("temporal ensemble weight m must be >= 0");
}

void TemporalEnsemble::add(const ActionChunk& chunk) {
  if (chunk.empty()) throw std::invalid_argument("temporal ensemble: an empty chunk");
  predictions_.push_back({chunk, 0});
}

Action TemporalEnsemble::next() {
  if (predictions_.empty()) throw std::logic_error("temporal ensemble: next() before add()");
  std::vector<Vec3> rotations;
  std::vector<double> weights;
  Action mean;
  mean.position = {0, 0, 0};
  mean.gripper = 0;
  double total = 0;
  for (const Prediction& p : predictions_) {
    const Action& a = p.chunk[p.age];
    const double w = std::exp(-m_ * static_cast<double>(weights.size()));
    for (std::size_t c = 0; c < 3; ++c) mean.position[c] += w * a.position[c];
    mean.gripper += w * a.gripper;
    rotations.push_back(a.rotation);
    weights.push_back(w);
    total += w;
  }
  for (double& c : mean.position) c /= total;
  mean.gripper /= total;
  mean.rotation = mean_rotation(rotations, weights);
  // Every prediction moves on a step; a chunk with nothing left for the next step goes.
  for (Prediction& p : predictions_) ++p.age;
  std::erase_if(predictions_, [](const Prediction& p) { return p.age >= p.chunk.size(); });
  return mean;
}

}  // namespace gambench::host
