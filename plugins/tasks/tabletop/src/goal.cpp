#include "tabletop/goal.hpp"

#include <BulletCollision/CollisionShapes/btCollisionShape.h>
#include <BulletCollision/CollisionDispatch/btCollisionObject.h>
#include <cmath>

namespace gambench::tabletop {
namespace {

constexpr double kFootprintSlack = 0.003;  // metres beyond the support's half-diagonal
constexpr double kRestingSpeed = 0.05;     // m/s
constexpr int kStrictSteps = 3;
const std::string kNotAboveTarget = "not above target";

struct Aabb {
  Vec3d min, max;
};

Aabb world_aabb(const btCollisionObject* object) {
  btVector3 lo, hi;
  object->getCollisionShape()->getAabb(object->getWorldTransform(), lo, hi);
  return {Vec3d(lo.x(), lo.y(), lo.z()), Vec3d(hi.x(), hi.y(), hi.z())};
}

// xy half-diagonal of an object's own footprint (independent of its yaw).
double half_diagonal(const btCollisionObject* object) {
  btVector3 lo, hi;
  btTransform identity;
  identity.setIdentity();
  object->getCollisionShape()->getAabb(identity, lo, hi);
  return 0.5 * std::hypot(hi.x() - lo.x(), hi.y() - lo.y());
}

// SimplerEnv's rule: within the support's footprint, above it with a small gap (or
// inside a container), and with `exclusive`, touching nothing but it and the robot. A
// drawer's other links (its cabinet) count as something else.
PredicateState on_or_in(const Predicate& p, sim::World& world) {
  PredicateState state;
  const btCollisionObject* object = world.object(p.object).collider();
  const btCollisionObject* support = scene_collider(world, p.support, p.support_link);
  const Aabb s = world_aabb(object), t = world_aabb(support);
  state.xy_distance = (0.5 * (s.min + s.max) - 0.5 * (t.min + t.max)).head<2>().norm();
  state.gap = s.min.z() - t.max.z();
  bool touching_other = false, touching_support = false;
  std::string other;
  for (const auto& contact : world.contacts(object)) {
    const bool on_support = contact.other_body == p.support && (p.support_link.empty() || contact.other_link == p.support_link);
    if (on_support) touching_support = true;
    else if (contact.other_body == p.support) touching_other = true, other = p.support + "'s " + contact.other_link;
    else if (contact.other_body != "robot") touching_other = true, other = contact.other_body;
  }
  const bool inside = state.xy_distance <= half_diagonal(support) + kFootprintSlack;
  const bool into = p.kind == PredicateKind::in;
  const bool above = state.gap <= p.gap_limit && (into ? s.min.z() >= t.min.z() - 0.005 : state.gap >= -0.01);
  const bool exclusive = !p.exclusive || !touching_other;
  state.holds = inside && above && exclusive;
  if (!inside) state.reason = kNotAboveTarget;
  else if (!exclusive) state.reason = "touching " + other;
  else if (!above) state.reason = state.gap > p.gap_limit ? "too high above target" : "below target";
  state.resting = touching_support && world.object(p.object).linear_velocity().norm() < kRestingSpeed;
  return state;
}

PredicateState at_region(const Predicate& p, sim::World& world) {
  PredicateState state;
  const Aabb s = world_aabb(world.object(p.object).collider());
  const Vec3d centre = 0.5 * (s.min + s.max);
  const Vec3d region_centre(0.5 * (p.region[0] + p.region[2]), 0.5 * (p.region[1] + p.region[3]), centre.z());
  state.xy_distance = (centre - region_centre).head<2>().norm();
  state.holds = centre.x() >= p.region[0] && centre.x() <= p.region[2] && centre.y() >= p.region[1] &&
                centre.y() <= p.region[3];
  if (!state.holds) state.reason = "not in region " + p.support;
  state.resting = world.object(p.object).linear_velocity().norm() < kRestingSpeed;
  return state;
}

// joint(d) >= v or <= v on the fixture's one joint; at rest when it barely moves.
PredicateState joint_bound(const Predicate& p, sim::World& world) {
  const sim::ArticulatedBody& body = world.articulated(p.object);
  const double q = body.joint_position(p.joint);
  PredicateState state;
  const bool at_least = p.kind == PredicateKind::joint_at_least;
  state.holds = at_least ? q >= p.joint_value : q <= p.joint_value;
  state.gap = q - p.joint_value;
  if (!state.holds) state.reason = p.object + " " + (at_least ? "not open enough" : "not closed enough");
  state.resting = std::abs(body.joint_velocity(p.joint)) < kRestingSpeed;
  return state;
}

}  // namespace

const btCollisionObject* scene_collider(sim::World& world, const std::string& body, const std::string& link) {
  return link.empty() ? world.object(body).collider() : world.articulated(body).collider(link);
}

double support_height(sim::World& world, const std::string& support, const std::string& support_link, bool into) {
  const Aabb box = world_aabb(scene_collider(world, support, support_link));
  return into ? box.min.z() + 0.005 : box.max.z();
}

PredicateState evaluate_predicate(const Predicate& predicate, sim::World& world) {
  switch (predicate.kind) {
    case PredicateKind::on:
    case PredicateKind::in: return on_or_in(predicate, world);
    case PredicateKind::at: return at_region(predicate, world);
    case PredicateKind::joint_at_least:
    case PredicateKind::joint_at_most: return joint_bound(predicate, world);
  }
  throw std::logic_error("predicate '" + predicate.text + "' has no evaluation");
}

void GoalTracker::reset() {
  completed_ = 0;
  resting_steps_ = 0;
  hit_obstacle_ = false;
}

bool GoalTracker::touched_obstacle(sim::World& world) const {
  for (const auto& obstacle : goal_.avoid) {
    for (const auto& contact : world.contacts(world.object(obstacle).collider())) {
      if (contact.other_body != "table") return true;
    }
  }
  return false;
}

GoalState GoalTracker::update(sim::World& world, const sim::ArmController& controller) {
  std::size_t predicates = 0;
  for (const auto& stage : goal_.stages) predicates += stage.size();
  std::vector<std::vector<PredicateState>> states;
  for (const auto& stage : goal_.stages) {
    states.emplace_back();
    for (const auto& p : stage) states.back().push_back(evaluate_predicate(p, world));
  }
  auto stage_holds = [&](std::size_t k) {
    for (const auto& s : states[k]) {
      if (!s.holds) return false;
    }
    return true;
  };
  while (completed_ < static_cast<int>(goal_.stages.size()) && stage_holds(static_cast<std::size_t>(completed_))) ++completed_;

  GoalState result;
  result.stages_completed = completed_;
  bool all_hold = true, released = controller.gripper_state() > 0.5, resting = true;
  const PredicateState* shown = nullptr;  // the first failing predicate, else the last
  for (std::size_t k = 0; k < goal_.stages.size(); ++k) {
    for (std::size_t i = 0; i < goal_.stages[k].size(); ++i) {
      const PredicateState& s = states[k][i];
      const Predicate& p = goal_.stages[k][i];
      resting = resting && s.resting;
      const bool footprint = p.kind == PredicateKind::on || p.kind == PredicateKind::in;
      if ((footprint && s.reason != kNotAboveTarget) || (p.kind == PredicateKind::at && s.holds)) result.over_target = true;
      released = released && controller.finger_contacts(p.object).empty();
      if (!s.holds && all_hold) {
        all_hold = false;
        result.failure_reason = predicates > 1 ? p.text + ": " + s.reason : s.reason;
        shown = &s;
      }
      if (all_hold) shown = &s;
    }
  }
  result.success = all_hold && completed_ == static_cast<int>(goal_.stages.size());
  if (!goal_.avoid.empty()) {
    hit_obstacle_ = hit_obstacle_ || touched_obstacle(world);
    if (hit_obstacle_) result.success = false, result.failure_reason = "hit_obstacle";
  }
  resting_steps_ = result.success && released && resting ? resting_steps_ + 1 : 0;
  result.success_strict = resting_steps_ >= kStrictSteps;
  result.diagnostics = {{"xy_distance", shown != nullptr ? shown->xy_distance : 0.0},
                        {"gap", shown != nullptr ? shown->gap : 0.0},
                        {"gripper", controller.gripper_state()},
                        {"resting_steps", static_cast<double>(resting_steps_)}};
  return result;
}

}  // namespace gambench::tabletop
