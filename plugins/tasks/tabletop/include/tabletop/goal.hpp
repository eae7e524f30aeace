// A task file's goal judged on the simulator state. A predicate holds or says why not;
// stages complete in order (a stage counts once every stage before it has), and an
// episode succeeds at a step where every stage is complete and every predicate holds.
// Strict success also needs the gripper open, nothing placed still held, and every
// placed object resting on its support, for 3 consecutive control steps. Touching one
// of the goal's `avoid` fixtures at any step fails the episode ("hit_obstacle").
#pragma once

#include <string>
#include <vector>

#include "sim/arm_controller.hpp"
#include "sim/world.hpp"
#include "tabletop/task_definition.hpp"

namespace gambench::tabletop {

struct PredicateState {
  bool holds = false;
  bool resting = false;     // on/in: touching its support and slow; at: slow
  std::string reason;       // why it does not hold: "not above target", "touching table"
  double xy_distance = 0, gap = 0;
};

// The collider of a rigid object (link empty) or of one link of an articulated fixture.
const btCollisionObject* scene_collider(sim::World& world, const std::string& body, const std::string& link);

// Where an object placed on (top) or in (floor) a support comes to rest.
double support_height(sim::World& world, const std::string& support, const std::string& support_link, bool into);

PredicateState evaluate_predicate(const Predicate& predicate, sim::World& world);

struct GoalState {
  bool success = false, success_strict = false;
  bool over_target = false;  // an on/in predicate's object within its support's footprint, or an at() holding
  int stages_completed = 0;
  std::string failure_reason;
  std::vector<NamedValue> diagnostics;
};

class GoalTracker final {
 public:
  explicit GoalTracker(const Goal& goal) : goal_(goal) {}
  void reset();
  // Judges the state after a control step (call once per step).
  GoalState update(sim::World& world, const sim::ArmController& controller);

 private:
  bool touched_obstacle(sim::World& world) const;

  const Goal& goal_;
  int completed_ = 0;
  int resting_steps_ = 0;
  bool hit_obstacle_ = false;  // latched: a touch at any step fails the episode
};

}  // namespace gambench::tabletop
