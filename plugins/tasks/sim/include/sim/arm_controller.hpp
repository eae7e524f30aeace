// End-effector control of a URDF arm with a parallel-jaw gripper: an absolute target
// pose in the robot base frame is solved by damped least-squares IK once per control
// period, and joint motors track the joint targets (interpolated) at the physics rate.
#pragma once

#include <string>
#include <vector>

#include "sim/kinematics.hpp"
#include "sim/world.hpp"

namespace gambench::sim {

struct ArmSpec {
  std::vector<std::string> arm_joints;
  std::string tool_link;
  std::string left_finger_joint, right_finger_joint;
  std::string left_finger_link, right_finger_link;
  // Each finger closes along this direction of the tool frame.
  Vec3d left_closing{0, -1, 0};
  Vec3d right_closing{0, 1, 0};
  double finger_open = 0.037;    // joint positions (m) for gripper command +1 and -1
  double finger_closed = 0.015;
  double arm_kp = 0.3, arm_kd = 1.0;  // motor gains (per step, 0..1)
  double arm_force_scale = 4.0;       // motor force limit = scale x URDF effort
  double finger_kp = 0.05, finger_kd = 1.0, finger_force = 10.0;
  double finger_friction = 2.0;
  double interpolation = 0.6;  // fraction of a control period over which targets move
  IkOptions ik;
};

struct ControlReport {
  bool reachable = true;        // IK met its tolerances
  double position_error = 0;    // metres between target and IK pose
  double rotation_error = 0;    // radians
};

struct GraspState {
  bool left_touching = false, right_touching = false;
  bool grasped = false;  // both touch with normals within 60 degrees of closing
};

class ArmController final {
 public:
  ArmController(World& world, ArticulatedBody& arm, ArmSpec spec);

  const ArmSpec& spec() const { return spec_; }
  const KinematicChain& chain() const { return chain_; }

  // One control period: solve IK for the target (position and rotation vector in the
  // robot base frame), then run physics_steps physics steps. The gripper command's sign
  // decides, as in SimplerEnv: >= 0 opens fully, < 0 closes; every policy is executed
  // the same way, and none is judged on a half-closed average of the two.
  // Non-finite targets throw std::invalid_argument; unreachable targets are clamped
  // to the nearest pose IK finds, and the report says by how much.
  ControlReport apply(const Vec3d& position, const Vec3d& rotation, double gripper, int physics_steps);

  VectorXd joint_positions() const;               // arm joints, from the physics state
  void reset(const VectorXd& arm_q, double gripper);  // teleport, zero velocity, targets held
  Transform tool_pose() const;                    // in the robot base frame, from physics
  double gripper_state() const;                   // finger opening mapped to [-1, 1]
  std::vector<double> all_joint_positions() const;  // arm joints then fingers

  GraspState grasp(const std::string& object_body) const;
  // Everything a finger or the tool touches other than the robot itself, for reasons.
  std::vector<ContactPoint> finger_contacts(const std::string& object_body) const;

 private:
  double finger_target(double gripper) const;
  IkResult solve(const Transform& target, const VectorXd& start) const;

  World& world_;
  ArticulatedBody& arm_;
  ArmSpec spec_;
  KinematicChain chain_;
  Transform base_;  // robot base in the world
};

}  // namespace gambench::sim
