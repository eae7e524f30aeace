#include "policy_core/held_out.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gambench::policy_core {
namespace {

Eigen::Matrix3d rotation_matrix(const Vec3& rotvec) {
  const Eigen::Vector3d r(rotvec[0], rotvec[1], rotvec[2]);
  const double angle = r.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, r / angle).toRotationMatrix();
}

double distance(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

void add_metric(std::vector<NamedValue>& metrics, const char* name, double value) {
  NamedValue metric;
  metric.name = name;
  metric.value = value;
  metrics.push_back(std::move(metric));
}

}  // namespace

DemoSplit split_held_out(const Dataset& data) {
  DemoSplit split;
  split.train.key = data.key;
  split.held_out.key = data.key + "/held-out";
  for (const Demo& demo : data.demos) (demo.held_out ? split.held_out : split.train).demos.push_back(demo);
  if (split.train.demos.empty() && !data.demos.empty()) {
    throw std::invalid_argument("all " + std::to_string(data.demos.size()) +
                                " demos are marked held out (mask/valid); none is left to train on");
  }
  return split;
}

HeldOutActionError held_out_action_error(Policy& policy, const Dataset& held_out) {
  HeldOutActionError error;
  std::size_t agreeing = 0;
  for (const Demo& demo : held_out.demos) {
    if (demo.convention != ActionConvention::absolute) continue;
    const std::size_t steps = std::min(demo.actions.size(), demo.observations.size());
    policy.reset({demo.task, demo.instruction, demo.spec.seed, demo.control_hz, static_cast<int>(steps)});
    for (std::size_t t = 0; t < steps;) {
      const ActionChunk chunk = policy.act(demo.observations[t]);
      if (chunk.empty()) break;
      for (std::size_t i = 0; i < chunk.size() && t + i < steps; ++i) {
        const Action& predicted = chunk[i];
        const Action& demonstrated = demo.actions[t + i];
        error.position_m += distance(predicted.position, demonstrated.position);
        const Eigen::AngleAxisd between(rotation_matrix(predicted.rotation).transpose() *
                                        rotation_matrix(demonstrated.rotation));
        error.rotation_rad += std::abs(between.angle());
        agreeing += (predicted.gripper >= 0.0) == (demonstrated.gripper >= 0.0);
        ++error.actions;
      }
      t += chunk.size();
    }
  }
  if (error.actions > 0) {
    const auto n = static_cast<double>(error.actions);
    error.position_m /= n;
    error.rotation_rad /= n;
    error.gripper_agreement = static_cast<double>(agreeing) / n;
  }
  return error;
}

void append_held_out_metrics(std::vector<NamedValue>& metrics, Policy& policy, const Dataset& held_out) {
  if (held_out.demos.empty()) return;
  add_metric(metrics, "heldout_demos", static_cast<double>(held_out.demos.size()));
  const HeldOutActionError error = held_out_action_error(policy, held_out);
  if (error.actions == 0) return;
  add_metric(metrics, "heldout_position_error", error.position_m);
  add_metric(metrics, "heldout_rotation_error", error.rotation_rad);
  add_metric(metrics, "heldout_gripper_agreement", error.gripper_agreement);
}

}  // namespace gambench::policy_core
