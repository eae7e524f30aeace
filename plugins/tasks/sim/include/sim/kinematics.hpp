// Forward kinematics, the geometric Jacobian and damped least-squares IK of a serial
// chain read from a URDF (root link to tool link), independent of the physics state,
// so IK can iterate on hypothetical joint positions.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "sim/urdf_model.hpp"

namespace gambench::sim {

using VectorXd = Eigen::VectorXd;

struct IkOptions {
  int max_iterations = 100;
  double damping = 0.02;             // lambda of (J J^T + lambda^2 I)^-1
  double rotation_weight = 0.2;      // metres of position error worth one radian
  double position_tolerance = 1e-4;  // metres
  double rotation_tolerance = 1e-3;  // radians
  double max_step = 0.2;             // radians (or metres) per iteration, for robustness
};

struct IkResult {
  VectorXd q;
  double position_error = 0;  // metres, at the returned q
  double rotation_error = 0;  // radians
  int iterations = 0;
  bool converged = false;
};

class KinematicChain final {
 public:
  // The chain of joints from the model's root to tool_link; `joints` names its movable
  // joints in the order q uses (every movable joint on the path must be listed).
  KinematicChain(const UrdfModel& model, const std::string& tool_link, const std::vector<std::string>& joints);

  int dofs() const { return static_cast<int>(joint_names_.size()); }
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  const VectorXd& lower() const { return lower_; }
  const VectorXd& upper() const { return upper_; }

  Transform forward(const VectorXd& q) const;  // tool frame in the root frame
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(const VectorXd& q) const;  // [linear; angular]
  IkResult inverse(const Transform& target, const VectorXd& seed, const IkOptions& options = {}) const;

 private:
  struct Step {
    Transform origin;
    JointType type = JointType::fixed;
    Vec3d axis{0, 0, 0};
    int q_index = -1;
  };
  std::vector<Step> steps_;
  std::vector<std::string> joint_names_;
  VectorXd lower_, upper_;
};

}  // namespace gambench::sim
