#include "sim/kinematics.hpp"

#include <algorithm>
#include <cmath>

namespace gambench::sim {

KinematicChain::KinematicChain(const UrdfModel& model, const std::string& tool_link,
                               const std::vector<std::string>& joints)
    : joint_names_(joints), lower_(static_cast<Eigen::Index>(joints.size())),
      upper_(static_cast<Eigen::Index>(joints.size())) {
  // Walk from the tool up to the root, then reverse.
  std::vector<const Joint*> path;
  for (std::string link = tool_link; link != model.links.front().name;) {
    const Joint* parent = nullptr;
    for (const auto& joint : model.joints) {
      if (joint.child == link) parent = &joint;
    }
    if (parent == nullptr) throw UrdfError(model.file.string() + ": no link '" + tool_link + "' below the root");
    path.push_back(parent);
    link = parent->parent;
  }
  std::reverse(path.begin(), path.end());
  for (const Joint* joint : path) {
    Step step{joint->origin, joint->type, joint->axis, -1};
    if (joint->type != JointType::fixed) {
      const auto found = std::find(joints.begin(), joints.end(), joint->name);
      if (found == joints.end()) {
        throw UrdfError(model.file.string() + ": joint '" + joint->name + "' moves the tool but is not controlled");
      }
      step.q_index = static_cast<int>(found - joints.begin());
      const bool limited = joint->type != JointType::continuous;
      lower_[step.q_index] = limited ? joint->lower : -1e9;
      upper_[step.q_index] = limited ? joint->upper : 1e9;
    }
    steps_.push_back(step);
  }
  for (const auto& name : joints) {
    if (std::none_of(path.begin(), path.end(), [&](const Joint* j) { return j->name == name; })) {
      throw UrdfError(model.file.string() + ": joint '" + name + "' is not on the path to '" + tool_link + "'");
    }
  }
}

namespace {

Transform joint_motion(JointType type, const Vec3d& axis, double q) {
  Transform motion = Transform::Identity();
  if (type == JointType::prismatic) {
    motion.translation() = q * axis;
  } else if (type != JointType::fixed) {
    motion.linear() = Eigen::AngleAxisd(q, axis).toRotationMatrix();
  }
  return motion;
}

Vec3d rotation_error(const Mat3d& target, const Mat3d& current) { return rotation_vector(target * current.transpose()); }

}  // namespace

Transform KinematicChain::forward(const VectorXd& q) const {
  Transform pose = Transform::Identity();
  for (const auto& step : steps_) {
    pose = pose * step.origin * joint_motion(step.type, step.axis, step.q_index >= 0 ? q[step.q_index] : 0.0);
  }
  return pose;
}

Eigen::Matrix<double, 6, Eigen::Dynamic> KinematicChain::jacobian(const VectorXd& q) const {
  Eigen::Matrix<double, 6, Eigen::Dynamic> j = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, dofs());
  const Vec3d tool = forward(q).translation();
  Transform pose = Transform::Identity();
  for (const auto& step : steps_) {
    pose = pose * step.origin;
    if (step.q_index >= 0) {
      const Vec3d axis = pose.linear() * step.axis;  // joint axis in the root frame
      if (step.type == JointType::prismatic) {
        j.block<3, 1>(0, step.q_index) = axis;
      } else {
        j.block<3, 1>(0, step.q_index) = axis.cross(tool - pose.translation());
        j.block<3, 1>(3, step.q_index) = axis;
      }
    }
    pose = pose * joint_motion(step.type, step.axis, step.q_index >= 0 ? q[step.q_index] : 0.0);
  }
  return j;
}

IkResult KinematicChain::inverse(const Transform& target, const VectorXd& seed, const IkOptions& options) const {
  IkResult result;
  result.q = seed.cwiseMax(lower_).cwiseMin(upper_);
  Eigen::Matrix<double, 6, 1> weights;
  weights << 1, 1, 1, options.rotation_weight, options.rotation_weight, options.rotation_weight;
  for (result.iterations = 0; result.iterations <= options.max_iterations; ++result.iterations) {
    const Transform pose = forward(result.q);
    Eigen::Matrix<double, 6, 1> error;
    error.head<3>() = target.translation() - pose.translation();
    error.tail<3>() = rotation_error(target.linear(), pose.linear());
    result.position_error = error.head<3>().norm();
    result.rotation_error = error.tail<3>().norm();
    if (result.position_error < options.position_tolerance && result.rotation_error < options.rotation_tolerance) {
      result.converged = true;
      break;
    }
    if (result.iterations == options.max_iterations) break;
    const Eigen::Matrix<double, 6, Eigen::Dynamic> j = weights.asDiagonal() * jacobian(result.q);
    const Eigen::Matrix<double, 6, 6> jjt =
        j * j.transpose() + options.damping * options.damping * Eigen::Matrix<double, 6, 6>::Identity();
    VectorXd dq = j.transpose() * jjt.ldlt().solve(weights.asDiagonal() * error);
    const double largest = dq.cwiseAbs().maxCoeff();
    if (largest > options.max_step) dq *= options.max_step / largest;
    result.q = (result.q + dq).cwiseMax(lower_).cwiseMin(upper_);
  }
  return result;
}

}  // namespace gambench::sim
