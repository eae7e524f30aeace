// Articulated fixtures in task files: a cabinet whose drawer slides on one prismatic
// joint. The joint goals judged on crafted joint positions, the joint's friction holding
// the drawer where it is left, "in the drawer" against "on the cabinet", the expert's
// pull, and the located errors of a fixture used wrongly.
#include <gtest/gtest.h>

#include <regex>

#include "broken_file.hpp"
#include "state_config.hpp"
#include "tabletop/tabletop_task.hpp"
#include "tabletop/task_file.hpp"

namespace gambench::tabletop {
namespace {

const std::string kTwoStages = R"g(stages = [["joint(drawer) >= 0.08"], ["in(block, drawer, exclusive)"]])g";

// Open the drawer, then put the block in it.
std::string drawer_scene(const std::string& goal = kTwoStages) {
  return R"toml([task]
name = "drawer_block"
instruction = "open the drawer and put the block in it"
max_steps = 100

[[object]]
name = "block"
shape = "box"
size = [0.035, 0.035, 0.035]
colour = [0.8, 0.1, 0.1]
mass = 0.05

[[object]]
name = "drawer"
asset = "objects/drawer_cabinet.urdf"
position = [0.42, 0.10]

[layout.grid.product]
object = "block"
centre = [0.26, -0.12]
x_offsets = [-0.03, 0.03]
y_offsets = [-0.03, -0.01, 0.01, 0.03]
yaws = [0.0, 0.3, -0.3]

[goal]
)toml" + goal + R"toml(

[expert]
strategies = [{ name = "left", side = 1, lift = 0.08 }, { name = "right", side = -1, lift = 0.08 }]
[[expert.step]]
pull = "drawer"
handle = "handle"
distance = 0.12
[[expert.step]]
pick = "block"
grasp_symmetry = 1.5707963267948966
[[expert.step]]
place = "block"
in = "drawer"
)toml";
}

using test::replaced;

// The first problem of a broken text: at `line` of broken.toml, with `fragment`.
void expect_problem(const std::string& text, int line, const std::string& fragment) {
  test::expect_problem(text, line, {fragment}, false);
}

class Drawer : public ::testing::Test {
 protected:
  explicit Drawer(const std::string& goal = kTwoStages)
      : task_(parse_task_text(drawer_scene(goal), "drawer_test.toml")) {
    task_.configure(test::state_config(5.0, 100));
    task_.reset(task_.episodes()[0]);
  }
  double slide() { return task_.world().articulated("drawer").joint_position("slide"); }
  void set_slide(double q) { task_.world().articulated("drawer").set_joint_positions({{"slide", q}}); }
  // The block set down (upright) at a point of the world, then physics for a while.
  void put_block(const Vec3d& at) {
    task_.world().object("block").set_pose(sim::make_transform(at, sim::Mat3d::Identity()));
    for (int i = 0; i < 200; ++i) task_.world().step();
  }
  TabletopTask task_;
};

TEST_F(Drawer, AnAssetWithOneSlideIsAFixtureObservedByItsDrawer) {
  const ObjectDefinition& drawer = task_.definition().object("drawer");
  EXPECT_TRUE(drawer.articulated());
  EXPECT_FALSE(drawer.movable);
  EXPECT_EQ(drawer.joint, "slide");
  EXPECT_EQ(drawer.moving_link, "drawer");
  set_slide(0.05);
  for (int i = 0; i < 5; ++i) task_.world().step();
  const Vec3d base = task_.world().articulated("drawer").link_pose("cabinet").translation();
  const Vec3d link = task_.world().articulated("drawer").link_pose("drawer").translation();
  EXPECT_NEAR((base - link).x(), 0.05, 1e-3);  // the slide's axis is the cabinet's -x
}

TEST_F(Drawer, TheJointGoalFailsShutAndHoldsOpen) {
  StepResult shut = task_.evaluate();
  EXPECT_EQ(shut.stages_completed, 0);
  EXPECT_EQ(shut.failure_reason, "joint(drawer) >= 0.08: drawer not open enough");
  set_slide(0.09);
  task_.world().step();
  const StepResult open = task_.evaluate();
  EXPECT_EQ(open.stages_completed, 1);
  EXPECT_EQ(open.stages, 2);
  EXPECT_FALSE(open.success);  // the block is still on the table
}

TEST_F(Drawer, FrictionHoldsTheDrawerWhereItIsLeft) {
  set_slide(0.10);
  for (int i = 0; i < 500; ++i) task_.world().step();  // a second
  EXPECT_NEAR(slide(), 0.10, 1e-3);
}

TEST_F(Drawer, ABlockInTheOpenDrawerCompletesBothStages) {
  set_slide(0.12);
  const sim::Transform drawer = task_.world().articulated("drawer").link_pose("drawer");
  put_block(drawer * Vec3d(-0.01, 0, 0.04));
  StepResult result;
  for (int i = 0; i < 4; ++i) result = task_.evaluate();
  EXPECT_TRUE(result.success) << result.failure_reason;
  EXPECT_TRUE(result.success_strict);
  EXPECT_EQ(result.stages_completed, 2);
}

TEST_F(Drawer, ABlockOnTheCabinetIsNotInTheDrawer) {
  set_slide(0.12);
  const sim::Transform cabinet = task_.world().articulated("drawer").link_pose("cabinet");
  put_block(cabinet * Vec3d(-0.05, 0, 0.12));  // on the top, over the drawer's back half
  const StepResult result = task_.evaluate();
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.failure_reason, "in(block, drawer, exclusive): touching drawer's cabinet");
}

class ShutDrawer : public Drawer {
 protected:
  ShutDrawer() : Drawer(R"g(all = ["joint(drawer) <= 0.02"])g") {}
};

TEST_F(ShutDrawer, AnUpperBoundHoldsShutAndFailsOpen) {
  EXPECT_TRUE(task_.evaluate().success);
  set_slide(0.05);
  task_.world().step();
  EXPECT_EQ(task_.evaluate().failure_reason, "drawer not closed enough");
}

TEST_F(Drawer, TheExpertOpensTheDrawerAndPutsTheBlockInIt) {
  for (std::size_t index : {std::size_t{0}, std::size_t{17}}) {
    const EpisodeSpec spec = task_.episodes()[index];
    Observation observation = task_.reset(spec);
    auto expert = task_.expert();
    expert->reset(spec, 11 + index);
    StepResult step;
    while (!step.done) {
      step = task_.step(expert->act(observation));
      observation = step.observation;
    }
    EXPECT_TRUE(step.success_strict) << "configuration " << index << ": " << step.failure_reason;
    EXPECT_TRUE(step.grasped);
    EXPECT_GT(slide(), 0.11);
  }
}

TEST(DrawerFile, AnObjectInTheWayOfADrawerThatStartsOpenIsRefused) {
  const std::string in_front = replaced(drawer_scene(), "centre = [0.26, -0.12]", "centre = [0.20, 0.10]");
  EXPECT_NO_THROW(parse_task_text(in_front, "shut.toml"));  // clear of the shut drawer
  const std::string open = replaced(in_front, "position = [0.42, 0.10]", "position = [0.42, 0.10]\njoint_start = 0.12");
  expect_problem(replaced(open, "distance = 0.12", "distance = -0.12"), 19, "and 'drawer' at (0.42, 0.1) overlap");
}

TEST(DrawerFile, AJointGoalOnARigidObjectIsRefused) {
  expect_problem(drawer_scene(R"g(all = ["joint(block) >= 0.05"])g"), 26, "'block' has no joint");
}

TEST(DrawerFile, AJointBoundOutsideTheLimitsIsRefused) {
  expect_problem(drawer_scene(R"g(all = ["joint(drawer) >= 0.2"])g"), 26, "outside joint 'slide''s limits [0, 0.13]");
}

TEST(DrawerFile, AnArticulatedFixtureCannotBeMovable) {
  expect_problem(replaced(drawer_scene(), "position = [0.42, 0.10]", "position = [0.42, 0.10]\nmovable = true"), 17,
                 "an articulated asset is a fixture");
}

TEST(DrawerFile, PullingARigidObjectIsRefused) {
  expect_problem(replaced(drawer_scene(), "pull = \"drawer\"", "pull = \"block\""), 31, "'block' has no joint to pull");
}

TEST(DrawerFile, APullBeyondTheSlideIsRefused) {
  expect_problem(replaced(drawer_scene(), "distance = 0.12", "distance = 0.2"), 33, "from 0 by 0.2 leaves its limits [0, 0.13]");
}

TEST(DrawerFile, APullNeedsItsHandle) {
  expect_problem(replaced(drawer_scene(), "handle = \"handle\"\n", ""), 31, "pull needs handle");
  expect_problem(replaced(drawer_scene(), "handle = \"handle\"", "handle = \"knob\""), 32, "no link 'knob'");
}

}  // namespace
}  // namespace gambench::tabletop
