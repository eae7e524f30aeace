#include "sim/arm_controller.hpp"

#include <cmath>
#include <stdexcept>

namespace gambench::sim {

ArmController::ArmController(World& world, ArticulatedBody& arm, ArmSpec spec)
    : world_(world), arm_(arm), spec_(std::move(spec)), chain_(arm.model(), spec_.tool_link, spec_.arm_joints),
      base_(arm.link_pose(arm.model().links.front().name)) {
  for (const auto& joint : spec_.arm_joints) {
    const double effort = arm_.model().joint(joint).effort;
    arm_.enable_position_control(joint, spec_.arm_kp, spec_.arm_kd, spec_.arm_force_scale * std::max(effort, 1.0));
  }
  for (const auto& joint : {spec_.left_finger_joint, spec_.right_finger_joint}) {
    arm_.enable_position_control(joint, spec_.finger_kp, spec_.finger_kd, spec_.finger_force);
  }
  arm_.couple_joints(spec_.left_finger_joint, spec_.right_finger_joint, spec_.finger_force);
  SurfaceMaterial fingers;
  fingers.friction = spec_.finger_friction;
  fingers.spinning_friction = 0.01;
  arm_.set_link_material(spec_.left_finger_link, fingers);
  arm_.set_link_material(spec_.right_finger_link, fingers);
}

double ArmController::finger_target(double gripper) const {
  return gripper >= 0.0 ? spec_.finger_open : spec_.finger_closed;
}

ControlReport ArmController::apply(const Vec3d& position, const Vec3d& rotation, double gripper, int physics_steps) {
  if (!position.allFinite() || !rotation.allFinite() || !std::isfinite(gripper)) {
    throw std::invalid_argument("non-finite end-effector target");
  }
  if (physics_steps < 1) throw std::invalid_argument("a control period needs at least one physics step");
  const VectorXd start = joint_positions();
  const IkResult ik = solve(make_transform(position, rotation_from_vector(rotation)), start);
  ControlReport report{ik.converged, ik.position_error, ik.rotation_error};

  const double finger = finger_target(gripper);
  arm_.set_position_target(spec_.left_finger_joint, finger);
  arm_.set_position_target(spec_.right_finger_joint, finger);
  const int moving_steps = std::max(1, static_cast<int>(std::lround(spec_.interpolation * physics_steps)));
  for (int step = 0; step < physics_steps; ++step) {
    const double fraction = std::min(1.0, static_cast<double>(step + 1) / moving_steps);
    const VectorXd target = start + fraction * (ik.q - start);
    for (int i = 0; i < chain_.dofs(); ++i) arm_.set_position_target(spec_.arm_joints[static_cast<std::size_t>(i)], target[i]);
    world_.step();
  }
  return report;
}

IkResult ArmController::solve(const Transform& target, const VectorXd& start) const {
  IkResult best = chain_.inverse(target, start, spec_.ik);
  if (best.converged) return best;
  // Damped least squares from the current pose can stall in a local minimum for far
  // targets; restart from a fixed set of seeds facing the target and keep the converged
  // solution closest to the current pose (or, failing that, the smallest error).
  auto score = [&](const IkResult& r) { return r.position_error + spec_.ik.rotation_weight * r.rotation_error; };
  const double azimuth = std::atan2(target.translation().y(), target.translation().x());
  for (double shoulder : {-0.5, 0.3}) {
    for (double elbow : {0.5, -0.5}) {
      for (double roll : {0.0, M_PI / 2, -M_PI / 2}) {
        for (double wrist : {1.2, 0.0}) {
          VectorXd seed = start;
          seed.head(5) << azimuth, shoulder, elbow, roll, wrist;
          const IkResult candidate = chain_.inverse(target, seed, spec_.ik);
          const bool better = candidate.converged
                                  ? (!best.converged || (candidate.q - start).norm() < (best.q - start).norm())
                                  : (!best.converged && score(candidate) < score(best));
          if (better) best = candidate;
        }
      }
    }
  }
  return best;
}

VectorXd ArmController::joint_positions() const {
  VectorXd q(chain_.dofs());
  for (int i = 0; i < chain_.dofs(); ++i) q[i] = arm_.joint_position(spec_.arm_joints[static_cast<std::size_t>(i)]);
  return q;
}

void ArmController::reset(const VectorXd& arm_q, double gripper) {
  std::map<std::string, double> positions;
  for (int i = 0; i < chain_.dofs(); ++i) positions[spec_.arm_joints[static_cast<std::size_t>(i)]] = arm_q[i];
  positions[spec_.left_finger_joint] = finger_target(gripper);
  positions[spec_.right_finger_joint] = finger_target(gripper);
  arm_.set_joint_positions(positions);
  for (const auto& [joint, value] : positions) arm_.set_position_target(joint, value);
}

Transform ArmController::tool_pose() const { return base_.inverse() * arm_.link_pose(spec_.tool_link); }

double ArmController::gripper_state() const {
  const double opening = 0.5 * (arm_.joint_position(spec_.left_finger_joint) + arm_.joint_position(spec_.right_finger_joint));
  return 2.0 * (opening - spec_.finger_closed) / (spec_.finger_open - spec_.finger_closed) - 1.0;
}

std::vector<double> ArmController::all_joint_positions() const {
  std::vector<double> out;
  for (const auto& joint : spec_.arm_joints) out.push_back(arm_.joint_position(joint));
  out.push_back(arm_.joint_position(spec_.left_finger_joint));
  out.push_back(arm_.joint_position(spec_.right_finger_joint));
  return out;
}

GraspState ArmController::grasp(const std::string& object_body) const {
  const Mat3d tool = arm_.link_pose(spec_.tool_link).linear();
  const double cos_limit = std::cos(60.0 * M_PI / 180.0);
  auto finger_holds = [&](const std::string& link, const Vec3d& closing_in_tool, bool& touching) {
    const Vec3d closing = (tool * closing_in_tool).normalized();
    bool holds = false;
    for (const auto& contact : world_.contacts(arm_.collider(link), object_body)) {
      touching = true;
      // contact.normal points from the object into the finger; the finger pushes the
      // object the opposite way, which must be close to the closing direction.
      if ((-contact.normal).dot(closing) >= cos_limit) holds = true;
    }
    return holds;
  };
  GraspState state;
  const bool left = finger_holds(spec_.left_finger_link, spec_.left_closing, state.left_touching);
  const bool right = finger_holds(spec_.right_finger_link, spec_.right_closing, state.right_touching);
  state.grasped = left && right;
  return state;
}

std::vector<ContactPoint> ArmController::finger_contacts(const std::string& object_body) const {
  auto contacts = world_.contacts(arm_.collider(spec_.left_finger_link), object_body);
  const auto right = world_.contacts(arm_.collider(spec_.right_finger_link), object_body);
  contacts.insert(contacts.end(), right.begin(), right.end());
  return contacts;
}

}  // namespace gambench::sim
