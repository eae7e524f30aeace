// An episode's behaviour mode, read from what the arm did rather than from what the
// expert meant: the side of an obstacle the carried object passed, the gripper's yaw on
// the object at the grasp, or which object was grasped first. A switch is a change of
// mode within the episode (a policy that does not commit). The labellers are plain
// geometry, so tests feed them crafted trajectories; ModeTracker feeds them the scene.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include <gambench/types.hpp>

#include "sim/arm_controller.hpp"
#include "sim/world.hpp"
#include "tabletop/task_definition.hpp"

namespace gambench::tabletop {

// A sequence of labels: the first is the mode, each change after it a switch.
class LabelSequence final {
 public:
  void add(int label);
  int first() const { return first_; }
  int last() const { return last_; }
  int changes() const { return changes_; }

 private:
  int first_ = -1, last_ = -1, changes_ = 0;
};

// Side of an obstacle: 0 left, 1 right of the line from the carried object's start through
// the obstacle, looking along it. The mode is the side where the object first passes the
// obstacle; switches are changes of side while it is within `gate` of passing.
class SideLabeller final {
 public:
  SideLabeller(const Eigen::Vector2d& start, const Eigen::Vector2d& obstacle, double gate = 0.06);
  void add(const Eigen::Vector2d& carried);  // call at every step while the object is held
  int mode() const { return mode_; }
  int switches() const { return sides_.changes(); }

 private:
  Eigen::Vector2d start_, obstacle_, along_;
  double distance_ = 0, gate_ = 0;
  double last_along_ = 0;
  bool started_ = false;
  int mode_ = -1;
  LabelSequence sides_;
};

// Order: the first object grasped is the mode; taking another object before the one
// taken last was put away is a switch.
class OrderLabeller final {
 public:
  void grasp(int object, bool last_put_away);  // call at each new grasp
  int mode() const { return mode_; }
  int switches() const { return switches_; }
  int holding() const { return holding_; }  // the object grasped last, -1 before any

 private:
  int mode_ = -1, switches_ = 0, holding_ = -1;
};

// The grasp mode whose yaw (relative to the object's) is nearest `relative_yaw`, the yaws
// being the same grasp after turns of `symmetry`.
int grasp_label(double relative_yaw, const std::vector<double>& yaws, double symmetry);

struct EpisodeMode {
  int mode = -1;  // index into the task's mode names; -1: none shown (never grasped, never passed)
  int switches = 0;
};

class ModeTracker final {
 public:
  explicit ModeTracker(const TaskDefinition& task) : task_(task) {}
  void reset(sim::World& world);
  // After each control step.
  void update(sim::World& world, const sim::ArmController& controller);
  EpisodeMode mode() const;
  // "mode", "mode_switches" and "modes" (how many there are), for the episode record.
  std::vector<NamedValue> diagnostics() const;

 private:
  void update_grasp(sim::World& world, const sim::ArmController& controller);
  void update_order(sim::World& world, const sim::ArmController& controller);

  const TaskDefinition& task_;
  std::optional<SideLabeller> side_;
  LabelSequence grasps_;
  OrderLabeller order_;
  std::vector<bool> was_grasped_;  // per mode object (order) or the one object (grasp)
};

}  // namespace gambench::tabletop
