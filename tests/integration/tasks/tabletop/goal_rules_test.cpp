// The goal predicates of task files judged on crafted simulator states (objects set in
// place by hand, then physics), and on the expert's own episode paused where it holds
// the object in the air or just above the target.
#include <gtest/gtest.h>

#include "state_config.hpp"
#include "tabletop/tabletop_task.hpp"
#include "tabletop/task_file.hpp"
#include "../../../support/expect_throws_message.hpp"

namespace gambench::tabletop {
namespace {

using sim::Mat3d;
using sim::Transform;
using sim::make_transform;

// Two blocks and a towel; `goal` is the [goal] table's body.
std::string scene(const std::string& goal) {
  return R"(
[task]
name = "test_blocks"
instruction = "stack the green block on the yellow block"

[[object]]
name = "green"
asset = "objects/green_block.urdf"
rest_z = 0.015

[[object]]
name = "yellow"
asset = "objects/yellow_block.urdf"
rest_z = 0.015

[[object]]
name = "towel"
asset = "objects/towel.urdf"
movable = false
position = [0.30, 0.16]

[regions]
far_left = [0.15, 0.10, 0.45, 0.30]

[layout.grid.corner_pairs]
objects = ["green", "yellow"]
centre = [0.32, -0.06]
half_edges = [0.05]
yaws = [0.0, 0.3]

[goal]
)" + goal + R"(

[expert]
strategies = [{ name = "straight", side = 0, lift = 0.08 }]
[[expert.step]]
pick = "green"
grasp_height = 0.003
grasp_symmetry = 1.5707963267948966
[[expert.step]]
place = "green"
on = "yellow"
release_clearance = 0.0
)";
}

class GoalRules : public ::testing::Test {
 protected:
  explicit GoalRules(const std::string& goal = "all = [\"on(green, yellow, exclusive)\"]")
      : task_(parse_task_text(scene(goal), "goal_rules_test.toml")) {
    task_.configure(test::state_config(5.0));
  }
  // Holds the arm still (at its home pose, gripper open) for n control steps.
  StepResult idle(int n) {
    Action hold;
    const Transform home = task_.controller().tool_pose();
    for (int k = 0; k < 3; ++k) hold.position[static_cast<std::size_t>(k)] = home.translation()[k];
    const Vec3d r = sim::rotation_vector(home.linear());
    for (int k = 0; k < 3; ++k) hold.rotation[static_cast<std::size_t>(k)] = r[k];
    StepResult result;
    for (int i = 0; i < n; ++i) result = task_.step(hold);
    return result;
  }
  // Sets `object` at `offset` from `anchor`'s frame origin (upright), then lets it settle.
  void put(const std::string& object, const std::string& anchor, const Vec3d& offset) {
    const Transform at = task_.world().object(anchor).pose();
    task_.world().object(object).set_pose(make_transform(at.translation() + offset, Mat3d::Identity()));
  }
  TabletopTask task_;
};

TEST_F(GoalRules, ObjectRestingOnTheTargetIsASuccessAndStrictAfterThreeSteps) {
  task_.reset(task_.episodes()[0]);
  put("green", "yellow", Vec3d(0, 0, 0.0305));
  const StepResult first = idle(1);
  EXPECT_TRUE(first.success) << first.failure_reason;
  EXPECT_FALSE(first.success_strict);  // resting for one step only
  EXPECT_EQ(first.stages_completed, 1);
  const StepResult later = idle(3);
  EXPECT_TRUE(later.success) << later.failure_reason;
  EXPECT_TRUE(later.success_strict);
  EXPECT_FALSE(later.grasped);
}

TEST_F(GoalRules, ObjectOnTheTableBesideTheTargetIsNotASuccess) {
  task_.reset(task_.episodes()[0]);
  const StepResult result = idle(2);
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.failure_reason, "not above target");
  EXPECT_EQ(result.stages_completed, 0);
  EXPECT_EQ(result.stages, 1);
}

class ExclusiveGoal : public GoalRules {
 protected:
  ExclusiveGoal() : GoalRules("all = [\"on(green, towel, exclusive)\"]") {}
};

class LenientGoal : public GoalRules {
 protected:
  LenientGoal() : GoalRules("all = [\"on(green, towel)\"]") {}
};

// 9 cm from the towel's centre (within its 9.9 cm half-diagonal), just off its edge.
TEST_F(ExclusiveGoal, ObjectWithinTheTargetsFootprintButOnTheTableFails) {
  task_.reset(task_.episodes()[0]);
  put("green", "towel", Vec3d(0.09, 0, 0.015));
  for (int i = 0; i < 20; ++i) task_.world().step();
  const StepResult result = task_.evaluate();
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.failure_reason, "touching table");
}

TEST_F(LenientGoal, WithoutExclusiveTheSameStateSucceeds) {
  task_.reset(task_.episodes()[0]);
  put("green", "towel", Vec3d(0.09, 0, 0.015));
  for (int i = 0; i < 20; ++i) task_.world().step();
  const StepResult result = task_.evaluate();
  EXPECT_TRUE(result.success) << result.failure_reason;
}

class TwoStageGoal : public GoalRules {
 protected:
  TwoStageGoal() : GoalRules("stages = [[\"on(green, towel)\"], [\"on(yellow, towel)\"]]") {}
};

TEST_F(TwoStageGoal, StagesCompleteInOrderAndSuccessNeedsBothToHold) {
  task_.reset(task_.episodes()[0]);
  put("yellow", "towel", Vec3d(0.04, 0, 0.019));  // the second stage first: it waits its turn
  StepResult step = idle(2);
  EXPECT_EQ(step.stages_completed, 0);
  EXPECT_FALSE(step.success);
  EXPECT_EQ(step.failure_reason, "on(green, towel): not above target");
  put("green", "towel", Vec3d(-0.04, 0, 0.019));
  step = idle(2);
  EXPECT_EQ(step.stages_completed, 2);
  EXPECT_TRUE(step.success) << step.failure_reason;
  put("yellow", "yellow", Vec3d(0, -0.25, 0.0));  // taken off again: complete, but no longer holding
  step = idle(2);
  EXPECT_EQ(step.stages_completed, 2);
  EXPECT_FALSE(step.success);
  EXPECT_EQ(step.failure_reason, "on(yellow, towel): not above target");
}

class RegionGoal : public GoalRules {
 protected:
  RegionGoal() : GoalRules("all = [\"at(green, far_left)\"]") {}
};

TEST_F(RegionGoal, AtHoldsWhereTheCentreIsInsideTheRegion) {
  task_.reset(task_.episodes()[0]);
  EXPECT_EQ(idle(1).failure_reason, "not in region far_left");
  put("green", "towel", Vec3d(0.0, 0.10, 0.015));  // y 0.26: inside far_left, off the towel
  const StepResult step = idle(4);
  EXPECT_TRUE(step.success) << step.failure_reason;
  EXPECT_TRUE(step.success_strict);
}

TEST_F(GoalRules, HeldInTheAirIsGraspedButNotSuccessAndClosedOnTheTargetIsNotStrict) {
  const EpisodeSpec spec = task_.episodes()[1];
  Observation observation = task_.reset(spec);
  auto expert = task_.expert();
  expert->reset(spec, 7);
  bool saw_held_in_air = false, saw_closed_over_target = false;
  StepResult step;
  while (!step.done) {
    step = task_.step(expert->act(observation));
    observation = step.observation;
    const double height = observation.objects[0].pose.position[2];
    if (step.grasped && height > 0.06 && !step.success) saw_held_in_air = true;
    if (step.success && observation.proprio.gripper < 0) {
      saw_closed_over_target = true;
      EXPECT_FALSE(step.success_strict) << "strict success while the gripper still holds the block";
    }
  }
  EXPECT_TRUE(saw_held_in_air);
  EXPECT_TRUE(saw_closed_over_target);
  EXPECT_TRUE(step.success) << step.failure_reason;
  EXPECT_TRUE(step.success_strict);
}

TEST_F(GoalRules, EpisodesAreReproducibleFromTheirFields) {
  const EpisodeSpec spec = task_.episodes()[5];
  const Observation a = task_.reset(spec);
  const Observation b = task_.reset(spec);
  EpisodeSpec other = spec;
  other.seed = 99;
  const Observation c = task_.reset(other);
  EXPECT_EQ(a.objects[0].pose.position, b.objects[0].pose.position);
  EXPECT_NE(a.objects[0].pose.position, c.objects[0].pose.position);  // the noise seed moves objects a little
}

TEST_F(GoalRules, ConfigRefusesAPhysicsRateThatIsNotAMultipleOfTheControlRate) {
  GAMBENCH_EXPECT_CONFIG_ERROR(task_.configure(test::state_config(3.0)), "physics_hz", ::testing::_);
}

}  // namespace
}  // namespace gambench::tabletop
