#include <cmath>

#include "tabletop/goal.hpp"
#include "tabletop/modes.hpp"
#include "tabletop/tabletop_task.hpp"

namespace gambench::tabletop {
namespace {

constexpr double kSideDeadband = 0.005;  // metres either side of the line: no side yet

Eigen::Vector2d xy(const sim::Transform& pose) { return pose.translation().head<2>(); }

}  // namespace

void LabelSequence::add(int label) {
  if (first_ < 0) first_ = label;
  else if (label != last_) ++changes_;
  last_ = label;
}

SideLabeller::SideLabeller(const Eigen::Vector2d& start, const Eigen::Vector2d& obstacle, double gate)
    : start_(start), obstacle_(obstacle), gate_(gate) {
  const Eigen::Vector2d line = obstacle - start;
  distance_ = line.norm();
  along_ = distance_ > 1e-9 ? Eigen::Vector2d(line / distance_) : Eigen::Vector2d(1, 0);
}

void SideLabeller::add(const Eigen::Vector2d& carried) {
  const double along = (carried - start_).dot(along_);
  const Eigen::Vector2d from_obstacle = carried - obstacle_;
  const double lateral = along_.x() * from_obstacle.y() - along_.y() * from_obstacle.x();
  const int side = lateral >= 0 ? 0 : 1;
  if (std::abs(along - distance_) <= gate_ && std::abs(lateral) > kSideDeadband) sides_.add(side);
  if (mode_ < 0 && started_ && last_along_ < distance_ && along >= distance_) mode_ = side;
  last_along_ = along;
  started_ = true;
}

void OrderLabeller::grasp(int object, bool last_put_away) {
  if (object == holding_) return;  // the same object taken again
  if (mode_ < 0) mode_ = object;
  else if (!last_put_away) ++switches_;
  holding_ = object;
}

int grasp_label(double relative_yaw, const std::vector<double>& yaws, double symmetry) {
  int best = -1;
  double nearest = 0;
  for (std::size_t k = 0; k < yaws.size(); ++k) {
    const double difference = relative_yaw - yaws[k];
    const double distance = std::abs(difference - symmetry * std::round(difference / symmetry));
    if (best < 0 || distance < nearest) best = static_cast<int>(k), nearest = distance;
  }
  return best;
}

void ModeTracker::reset(sim::World& world) {
  const ModeDefinition& m = task_.modes;
  side_.reset();
  if (m.kind == ModeKind::side) side_.emplace(xy(world.object(m.carried).pose()), xy(world.object(m.obstacle).pose()));
  grasps_ = LabelSequence{};
  order_ = OrderLabeller{};
  was_grasped_.assign(m.kind == ModeKind::order ? m.names.size() : 1, false);
}

void ModeTracker::update(sim::World& world, const sim::ArmController& controller) {
  switch (task_.modes.kind) {
    case ModeKind::side:
      if (controller.grasp(task_.modes.carried).grasped) side_->add(xy(world.object(task_.modes.carried).pose()));
      break;
    case ModeKind::grasp: update_grasp(world, controller); break;
    case ModeKind::order: update_order(world, controller); break;
    case ModeKind::none: break;
  }
}

// At each new grasp of the object: which grasp it is, by the gripper's yaw on it.
void ModeTracker::update_grasp(sim::World& world, const sim::ArmController& controller) {
  const ModeDefinition& m = task_.modes;
  const bool grasped = controller.grasp(m.object).grasped;
  if (grasped && !was_grasped_[0]) {
    const double relative = gripper_yaw(controller.tool_pose().linear()) - yaw_of(world.object(m.object).pose().linear());
    grasps_.add(grasp_label(relative, m.yaws, m.symmetry));
  }
  was_grasped_[0] = grasped;
}

// At each new grasp of one of the objects: whether the one taken before is in the container.
void ModeTracker::update_order(sim::World& world, const sim::ArmController& controller) {
  const ModeDefinition& m = task_.modes;
  for (std::size_t i = 0; i < m.names.size(); ++i) {
    const bool grasped = controller.grasp(m.names[i]).grasped;
    if (grasped && !was_grasped_[i]) {
      bool put_away = true;
      if (order_.holding() >= 0) {
        Predicate in_container;
        in_container.kind = PredicateKind::in;
        in_container.object = m.names[static_cast<std::size_t>(order_.holding())];
        in_container.support = m.container;
        in_container.gap_limit = 0.06;
        in_container.support_link = support_link(task_.object(m.container), true);
        put_away = evaluate_predicate(in_container, world).holds;
      }
      order_.grasp(static_cast<int>(i), put_away);
    }
    was_grasped_[i] = grasped;
  }
}

EpisodeMode ModeTracker::mode() const {
  switch (task_.modes.kind) {
    case ModeKind::side: return {side_ ? side_->mode() : -1, side_ ? side_->switches() : 0};
    case ModeKind::grasp: return {grasps_.first(), grasps_.changes()};
    case ModeKind::order: return {order_.mode(), order_.switches()};
    case ModeKind::none: break;
  }
  return {};
}

std::vector<NamedValue> ModeTracker::diagnostics() const {
  const EpisodeMode m = mode();
  return {{"mode", static_cast<double>(m.mode)},
          {"mode_switches", static_cast<double>(m.switches)},
          {"modes", static_cast<double>(task_.modes.names.size())}};
}

}  // namespace gambench::tabletop
