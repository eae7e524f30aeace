// The success, strict-success and grasp rules of the pick-and-place framework, on
// states reached by physics: objects set on the target by hand, and the expert's own
// episode paused where it holds the object in the air or just above the target.
#include <gtest/gtest.h>

#include "sim/pick_place_task.hpp"

namespace gambench::sim {
namespace {

PickPlaceDefinition blocks() {
  PickPlaceDefinition d;
  d.name = "test_blocks";
  d.instruction = "stack the green block on the yellow block";
  d.source_asset = "objects/green_block.urdf";
  d.target_asset = "objects/yellow_block.urdf";
  d.target_static = false;
  d.source_rest_z = 0.015;
  d.target_rest_z = 0.015;
  d.exclusive_contact = true;
  d.grid = corner_pair_grid(d.name, {0.30, 0.0, 0.0}, 0.05, {0.0});
  d.source_yaws = {0.0};
  d.strategies = {{"straight", 0, 0.08}};
  d.grasp_height = 0.003;
  d.release_clearance = 0.0;
  return d;
}

class PickPlaceRules : public ::testing::Test {
 protected:
  PickPlaceRules() : task_(blocks()) {
    Config config;
    config.set("control_hz", 5.0, "test");
    config.set("physics_hz", 500.0, "test");
    config.set("max_steps", std::int64_t{60}, "test");
    config.set("image_size", std::int64_t{0}, "test");
    config.set("wrist_camera", false, "test");
    task_.configure(config);
  }
  // Holds the arm still (at its home pose, gripper open) for n control steps.
  StepResult idle(int n) {
    Action hold;
    const Transform home = task_.controller().tool_pose();
    for (int k = 0; k < 3; ++k) hold.position[static_cast<std::size_t>(k)] = home.translation()[k];
    const Vec3d r = rotation_vector(home.linear());
    for (int k = 0; k < 3; ++k) hold.rotation[static_cast<std::size_t>(k)] = r[k];
    StepResult result;
    for (int i = 0; i < n; ++i) result = task_.step(hold);
    return result;
  }
  PickPlaceTask task_;
};

TEST_F(PickPlaceRules, ObjectRestingOnTheTargetIsASuccessAndStrictAfterThreeSteps) {
  const EpisodeSpec spec = task_.episodes()[0];
  task_.reset(spec);
  const Transform target = task_.world().object("target").pose();
  task_.world().object("source").set_pose(make_transform(target.translation() + Vec3d(0, 0, 0.0305), Mat3d::Identity()));
  const StepResult first = idle(1);
  EXPECT_TRUE(first.success) << first.failure_reason;
  EXPECT_FALSE(first.success_strict);  // resting for one step only
  const StepResult later = idle(3);
  EXPECT_TRUE(later.success) << later.failure_reason;
  EXPECT_TRUE(later.success_strict);
  EXPECT_FALSE(later.grasped);
}

TEST_F(PickPlaceRules, ObjectOnTheTableBesideTheTargetIsNotASuccess) {
  task_.reset(task_.episodes()[0]);
  const StepResult result = idle(2);
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.failure_reason, "not above target");
}

TEST(PickPlaceExclusive, ObjectWithinTheTargetsFootprintButOnTheTableFails) {
  PickPlaceDefinition d = blocks();
  d.target_asset = "objects/towel.urdf";  // 14 x 14 cm, 4 mm thick
  d.target_static = true;
  d.target_rest_z = 0.0;
  PickPlaceTask task(d);
  task.reset(task.episodes()[0]);
  const Transform towel = task.world().object("target").pose();
  // 7.5 cm from the towel's centre (within its 9.9 cm half-diagonal), just off its edge.
  task.world().object("source").set_pose(make_transform(towel.translation() + Vec3d(0.09, 0, 0.015), Mat3d::Identity()));
  for (int i = 0; i < 20; ++i) task.world().step();
  const StepResult result = task.evaluate();
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.failure_reason, "touching table");
  d.exclusive_contact = false;  // the spoon-on-towel rule allows it
  PickPlaceTask lenient(d);
  lenient.reset(lenient.episodes()[0]);
  lenient.world().object("source").set_pose(make_transform(towel.translation() + Vec3d(0.09, 0, 0.015), Mat3d::Identity()));
  for (int i = 0; i < 20; ++i) lenient.world().step();
  EXPECT_TRUE(lenient.evaluate().success) << lenient.evaluate().failure_reason;
}

TEST_F(PickPlaceRules, HeldInTheAirIsGraspedButNotSuccessAndClosedOnTheTargetIsNotStrict) {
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

TEST_F(PickPlaceRules, EpisodesAreReproducibleFromTheirFields) {
  const EpisodeSpec spec = task_.episodes()[5];
  const Observation a = task_.reset(spec);
  const Observation b = task_.reset(spec);
  EpisodeSpec other = spec;
  other.seed = 99;
  const Observation c = task_.reset(other);
  EXPECT_EQ(a.objects[0].pose.position, b.objects[0].pose.position);
  EXPECT_NE(a.objects[0].pose.position, c.objects[0].pose.position);  // the noise seed moves objects a little
}

TEST_F(PickPlaceRules, ConfigRefusesAPhysicsRateThatIsNotAMultipleOfTheControlRate) {
  Config config;
  config.set("control_hz", 3.0, "test");
  config.set("physics_hz", 500.0, "test");
  config.set("max_steps", std::int64_t{60}, "test");
  config.set("image_size", std::int64_t{0}, "test");
  config.set("wrist_camera", false, "test");
  try {
    task_.configure(config);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "physics_hz");
  }
}

}  // namespace
}  // namespace gambench::sim
