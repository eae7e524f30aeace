#include "evaluation/open_loop.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace gambench::host {
namespace {

std::array<double, 9> rotation_matrix(const Vec3& r) {
  const double angle = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  if (angle < 1e-12) return {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double x = r[0] / angle, y = r[1] / angle, z = r[2] / angle, c = std::cos(angle), s = std::sin(angle),
               t = 1 - c;
  return {t * x * x + c,     t * x * y - s * z, t * x * z + s * y,
          t * x * y + s * z, t * y * y + c,     t * y * z - s * x,
          t * x * z - s * y, t * y * z + s * x, t * z * z + c};
}

}  // namespace

double rotation_angle_between(const Vec3& a, const Vec3& b) {
  const auto ma = rotation_matrix(a), mb = rotation_matrix(b);
  double trace = 0;  // trace(A^T B)
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) trace += ma[3 * j + i] * mb[3 * j + i];
  }
  return std::acos(std::clamp((trace - 1) / 2, -1.0, 1.0)) * 180.0 / M_PI;
}

void OpenLoopErrors::add(const Action& predicted, const Action& demonstrated) {
  position += std::sqrt(std::pow(predicted.position[0] - demonstrated.position[0], 2) +
                        std::pow(predicted.position[1] - demonstrated.position[1], 2) +
                        std::pow(predicted.position[2] - demonstrated.position[2], 2));
  rotation += rotation_angle_between(predicted.rotation, demonstrated.rotation);
  gripper += std::abs(predicted.gripper - demonstrated.gripper);
  ++count;
}

OpenLoopResult evaluate_open_loop(Policy& policy, const std::string& policy_name, const Dataset& data,
                                  const OpenLoopObserver& observer) {
  OpenLoopResult result;
  for (std::size_t d = 0; d < data.demos.size(); ++d) {
    const auto& demo = data.demos[d];
    policy.reset({demo.task, demo.instruction, demo.spec.seed, demo.control_hz, 0});
    std::size_t replan = 0;
    for (std::size_t t = 0; t < demo.observations.size();) {
      const ActionChunk chunk = policy.act(demo.observations[t]);
      if (chunk.empty()) throw std::runtime_error("policy '" + policy_name + "' returned an empty chunk");
      if (result.by_start.size() <= replan) result.by_start.resize(replan + 1);
      for (std::size_t i = 0; i < chunk.size() && t + i < demo.actions.size(); ++i) {
        result.all.add(chunk[i], demo.actions[t + i]);
        result.by_start[replan].add(chunk[i], demo.actions[t + i]);
        if (observer) {
          observer(d, demo.spec,
                   PolicyStep{static_cast<int>(t + i), static_cast<int>(replan), i, &demo.observations[t], &chunk[i]},
                   demo.actions[t + i]);
        }
      }
      t += chunk.size();
      ++replan;
    }
  }
  return result;
}

}  // namespace gambench::host
