#include "expert.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "readers.hpp"

namespace gambench::tabletop {
namespace {

using Keyframe = TabletopExpert::Keyframe;

sim::Transform from_pose(const Pose& pose) {
  return sim::make_transform(Vec3d(pose.position[0], pose.position[1], pose.position[2]),
                             sim::rotation_from_vector(Vec3d(pose.rotation[0], pose.rotation[1], pose.rotation[2])));
}


sim::Mat3d top_down(double yaw) {
  return Eigen::AngleAxisd(yaw, Vec3d::UnitZ()).toRotationMatrix() *
         Eigen::AngleAxisd(M_PI / 2, Vec3d::UnitY()).toRotationMatrix();
}

const Pose& pose_of(const Observation& observation, const std::string& name) {
  for (const auto& o : observation.objects) {
    if (o.name == name) return o.pose;
  }
  throw std::invalid_argument("the observation has no object '" + name + "'");
}

// Plans keyframes primitive by primitive, each starting where the last one ended.
class Planner {
 public:
  Planner(TabletopTask& task, const Strategy& strategy, const Observation& observation)
      : task_(task), strategy_(strategy), observation_(observation) {
    const Pose& tool = observation.proprio.end_effector;
    plan_.push_back({Vec3d(tool.position[0], tool.position[1], tool.position[2]), gripper_yaw(from_pose(tool).linear()), 1, 0});
  }

  void pick(const Primitive& p) {
    const Pose& object = pose_of(observation_, p.object);
    // The strategy's grasp turn rotates the grasp, point and yaw, about the object's z axis.
    sim::Transform frame = from_pose(object);
    if (strategy_.grasp_turn != 0) frame.rotate(Eigen::AngleAxisd(strategy_.grasp_turn, Vec3d::UnitZ()));
    const Vec3d grasp = frame * Vec3d(p.grasp_along, 0, 0) + Vec3d(0, 0, p.grasp_height);
    const double yaw = nearest_equivalent_yaw(yaw_of(frame.linear()) + p.grasp_yaw_offset, p.grasp_symmetry, last().yaw);
    const double lift = strategy_.lift_height;
    approach(grasp + Vec3d(0, 0, lift), yaw);
    add(grasp, yaw, 1, 1.0);
    add(grasp, yaw, -1, 0.6);
    add(grasp + Vec3d(0, 0, lift), yaw, -1, 0.8);
    held_offset_ = frame.linear() * Vec3d(p.grasp_along, 0, 0);
    held_rest_z_ = task_.definition().object(p.object).rest_z;
    held_grasp_height_ = p.grasp_height;
  }

  void place(const Primitive& p) {
    const ObjectDefinition& support = task_.definition().object(p.support);
    const std::string link = support_link(support, p.into);
    // The object rests on the support's top (or a container's floor) after a short drop;
    // a support pushed, or a drawer pulled, earlier in the plan is where that left it.
    const double z =
        support_height(task_.world(), p.support, link, p.into) + held_rest_z_ + held_grasp_height_ + p.release_clearance;
    const bool moves = link.empty() || p.into;  // a pull moves the drawer, not the cabinet's top
    const sim::Transform frame = support_frame(support, link);
    const Vec3d centre = frame.translation() + (moves ? moved_by_plan(p.support) : Vec3d::Zero());
    const Vec3d offset = frame.linear() * Vec3d(p.place_offset.x(), p.place_offset.y(), 0);
    const Vec3d at(centre.x() + offset.x() + held_offset_.x(), centre.y() + offset.y() + held_offset_.y(), z);
    const double yaw = last().yaw, lift = strategy_.lift_height;
    if (p.detour > 0) {
      via_point(at + Vec3d(0, 0, lift), yaw, p.detour, 0.8);  // round an obstacle on the strategy's side
      add(at + Vec3d(0, 0, lift), yaw, -1, 0.8);
    } else {
      add(at + Vec3d(0, 0, lift), yaw, -1, 1.6);
    }
    add(at, yaw, -1, 0.8);
    add(at, yaw, 1, 0.8);
    add(at + Vec3d(0, 0, 0.06), yaw, 1, 0.6);
  }

  // From behind the object, fingers closed, through to where its centre reaches the
  // region's centre; the fingers' flat side faces the push. Then up, and open.
  void push(const Primitive& p) {
    const Pose& object = pose_of(observation_, p.object);
    const Vec3d from = Vec3d(object.position[0], object.position[1], 0) + moved_by_plan(p.object);
    const Vec3d to(0.5 * (p.region[0] + p.region[2]), 0.5 * (p.region[1] + p.region[3]), 0);
    Vec3d direction = to - from;
    if (direction.norm() < 1e-6) direction = Vec3d(1, 0, 0);
    direction.normalize();
    const LocalBounds b = local_bounds(task_.definition().object(p.object).model);
    const double standoff = 0.5 * (b.max - b.min).head<2>().norm() + 0.02;
    const double yaw = nearest_equivalent_yaw(std::atan2(direction.y(), direction.x()), M_PI, last().yaw);
    const Vec3d behind = from - standoff * direction + Vec3d(0, 0, p.push_height);
    const Vec3d end = to - standoff * direction + Vec3d(0, 0, p.push_height);
    moved_[p.object] = moved_by_plan(p.object) + (to - from);
    approach(behind + Vec3d(0, 0, strategy_.lift_height), yaw);
    add(behind + Vec3d(0, 0, strategy_.lift_height), yaw, -1, 0.4);
    add(behind, yaw, -1, 0.8);
    add(end, yaw, -1, 0.4 + 8.0 * (end - behind).norm());
    add(end + Vec3d(0, 0, 0.06), yaw, -1, 0.6);
    add(end + Vec3d(0, 0, 0.06), yaw, 1, 0.4);  // open again, as after every other step
  }

  // Grasp the handle from above, the fingers closing along the slide, and move it along
  // the joint's axis; then let go and rise.
  void pull(const Primitive& p) {
    const ObjectDefinition& o = task_.definition().object(p.object);
    const sim::ArticulatedBody& body = task_.world().articulated(p.object);
    const Vec3d handle = body.link_pose(p.handle).translation() + moved_by_plan(p.object);
    const Vec3d axis = body.link_pose(o.moving_link).linear() * o.model.joint(o.joint).axis;
    const Vec3d along = p.distance * Vec3d(axis.x(), axis.y(), 0).normalized();
    const double yaw = nearest_equivalent_yaw(std::atan2(-axis.x(), axis.y()), M_PI, last().yaw);
    const double lift = strategy_.lift_height;
    approach(handle + Vec3d(0, 0, lift), yaw);
    add(handle, yaw, 1, 1.0);
    add(handle, yaw, -1, 0.6);
    add(handle + along, yaw, -1, 0.6 + 8.0 * along.norm());
    add(handle + along, yaw, 1, 0.6);
    add(handle + along + Vec3d(0, 0, 0.06), yaw, 1, 0.6);
    moved_[p.object] = moved_by_plan(p.object) + along;
  }

  std::vector<Keyframe> finish() { return std::move(plan_); }

 private:
  const Keyframe& last() const { return plan_.back(); }
  // Where a support stands at the start: a rigid object's observed pose, or the frame of
  // the fixture's link that holds things (at the start both coincide with the observed one).
  sim::Transform support_frame(const ObjectDefinition& support, const std::string& link) const {
    if (link.empty()) return from_pose(pose_of(observation_, support.name));
    return task_.world().articulated(support.name).link_pose(link);
  }
  Vec3d moved_by_plan(const std::string& fixture) const {
    const auto found = moved_.find(fixture);
    return found == moved_.end() ? Vec3d::Zero() : found->second;
  }
  void add(const Vec3d& p, double yaw, double gripper, double duration) { plan_.push_back({p, yaw, gripper, duration}); }

  // Through the strategy's via-point to above the next grasp, opening on the way.
  void approach(const Vec3d& above, double yaw) {
    via_point(above, yaw, task_.definition().expert.approach_offset, 0.8);
    add(above, yaw, 1, 0.8);
  }

  // The strategy's via-point on the way to `target`: halfway, moved `offset` sideways, at
  // the target's height.
  void via_point(const Vec3d& target, double yaw, double offset, double duration) {
    const Vec3d start = last().position;
    Vec3d along = target - start;
    along.z() = 0;
    const Vec3d left = along.norm() > 1e-6 ? Vec3d(-along.y(), along.x(), 0).normalized() : Vec3d(0, 1, 0);
    Vec3d via = 0.5 * (start + target) + strategy_.approach_side * offset * left;
    via.z() = target.z();
    const double start_yaw = last().yaw;
    add(via, start_yaw + 0.5 * wrap_angle(yaw - start_yaw), last().gripper, duration);
  }

  TabletopTask& task_;
  const Strategy& strategy_;
  const Observation& observation_;
  std::vector<Keyframe> plan_;
  Vec3d held_offset_ = Vec3d::Zero();
  double held_rest_z_ = 0, held_grasp_height_ = 0;
  std::map<std::string, Vec3d> moved_;  // how far each pushed object or pulled drawer has gone
};

// The strategy's steps, in its order, as keyframes.
std::vector<Keyframe> plan(TabletopTask& task, const Strategy& strategy, const Observation& observation) {
  const auto& steps = task.definition().expert.primitives;
  Planner planner(task, strategy, observation);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const Primitive& p = steps[strategy.order.empty() ? i : strategy.order[i]];
    switch (p.kind) {
      case PrimitiveKind::pick: planner.pick(p); break;
      case PrimitiveKind::place: planner.place(p); break;
      case PrimitiveKind::push: planner.push(p); break;
      case PrimitiveKind::pull: planner.pull(p); break;
    }
  }
  return planner.finish();
}

// Keyframe by keyframe, the mean of several plans of the same shape: positions, yaws
// (unwrapped against the first plan's), durations, and the gripper's sign.
std::vector<Keyframe> mean_plan(const std::vector<std::vector<Keyframe>>& plans, const std::string& task) {
  std::vector<Keyframe> mean = plans.front();
  for (const auto& other : plans) {
    if (other.size() != mean.size()) {
      throw std::invalid_argument("task '" + task + "': its strategies' plans differ in length, so they have no mean path");
    }
  }
  const double n = static_cast<double>(plans.size());
  for (std::size_t k = 0; k < mean.size(); ++k) {
    Vec3d position = Vec3d::Zero();
    double yaw = 0, gripper = 0, duration = 0;
    for (const auto& other : plans) {
      position += other[k].position / n;
      yaw += (plans.front()[k].yaw + wrap_angle(other[k].yaw - plans.front()[k].yaw)) / n;
      gripper += other[k].gripper / n;
      duration += other[k].duration / n;
    }
    mean[k] = {position, yaw, gripper >= 0 ? 1.0 : -1.0, duration};
  }
  return mean;
}

}  // namespace

void TabletopExpert::reset(const EpisodeSpec&, std::uint64_t seed) {
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  const auto& e = task_.definition().expert;
  const std::size_t drawn = std::uniform_int_distribution<std::size_t>(0, e.strategies.size() - 1)(rng);
  strategy_ = e.strategies.at(e.cycle_strategies ? seed % e.strategies.size() : drawn);
  speed_ = std::uniform_real_distribution<double>(e.speed_min, e.speed_max)(rng);
  warp_ = std::uniform_real_distribution<double>(-e.warp, e.warp)(rng);
  step_ = 0;
  finished_ = false;
  plan_.clear();
}

Action TabletopExpert::act(const Observation& observation) {
  if (plan_.empty()) build_plan(observation);
  // Time along the plan: a global speed scale and a smooth monotone warp
  // tau + a sin(2 pi tau) / (2 pi), |a| < 1.
  const double seconds = static_cast<double>(++step_) / task_.info().control_hz;
  const double tau = std::min(1.0, seconds * speed_ / total_);
  const double warped = std::clamp(tau + warp_ * std::sin(2 * M_PI * tau) / (2 * M_PI), 0.0, 1.0);
  finished_ = tau >= 1.0;
  return sample(warped * total_);
}

void TabletopExpert::build_plan(const Observation& observation) {
  if (task_.expert_kind() == "mean_of_strategies") {
    std::vector<std::vector<Keyframe>> plans;
    for (const auto& strategy : task_.definition().expert.strategies) plans.push_back(plan(task_, strategy, observation));
    plan_ = mean_plan(plans, task_.definition().name);
  } else {
    plan_ = plan(task_, strategy_, observation);
  }
  total_ = 0;
  for (const auto& k : plan_) total_ += k.duration;
}

Action TabletopExpert::sample(double t) const {
  std::size_t i = 1;
  double begin = 0;
  while (i + 1 < plan_.size() && t > begin + plan_[i].duration) begin += plan_[i++].duration;
  const Keyframe& a = plan_[i - 1];
  const Keyframe& b = plan_[i];
  const double s = b.duration > 0 ? std::clamp((t - begin) / b.duration, 0.0, 1.0) : 1.0;
  const double smooth = s * s * (3 - 2 * s);  // ease in and out
  const Vec3d p = a.position + smooth * (b.position - a.position);
  const double yaw = a.yaw + smooth * wrap_angle(b.yaw - a.yaw);
  Action action;
  for (int k = 0; k < 3; ++k) action.position[static_cast<std::size_t>(k)] = p[k];
  const Vec3d r = sim::rotation_vector(top_down(yaw));
  for (int k = 0; k < 3; ++k) action.rotation[static_cast<std::size_t>(k)] = r[k];
  // The gripper is commanded from the start of a segment that changes it, so a fast
  // timing cannot skip the close (or release) between two 5 Hz samples.
  action.gripper = t > begin ? b.gripper : a.gripper;
  return action;
}

}  // namespace gambench::tabletop
