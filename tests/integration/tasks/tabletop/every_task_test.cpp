// Every task file the tabletop plugin ships (the WidowX tasks and the four LIBERO-like
// suites), cheaply: it loads with its 24-configuration grid, its expert solves two grid
// configurations strictly with every stage completed, and every goal predicate is false
// in the scene as it starts and true where the expert leaves it; and each predicate,
// on a state crafted for it alone (the object set down where it should be, or just
// out of it; the joint set), holds and does not.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include <btBulletCollisionCommon.h>

#include "state_config.hpp"
#include "tabletop/goal.hpp"
#include "tabletop/tabletop_task.hpp"
#include "tabletop/task_file.hpp"

namespace gambench::tabletop {
namespace {

std::vector<std::string> shipped_task_files() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(GAMBENCH_SOURCE_TASK_DIR)) {
    if (entry.is_regular_file() && entry.path().extension() == ".toml") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Each predicate's state, "stage k: text" for messages.
std::vector<std::pair<std::string, bool>> predicates(const TaskDefinition& d, sim::World& world) {
  std::vector<std::pair<std::string, bool>> out;
  for (std::size_t k = 0; k < d.goal.stages.size(); ++k) {
    for (const auto& p : d.goal.stages[k]) {
      out.emplace_back("stage " + std::to_string(k + 1) + ": " + p.text, evaluate_predicate(p, world).holds);
    }
  }
  return out;
}

class EveryTask : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryTask, LoadsAndItsExpertMakesEveryGoalTrueFromFalse) {
  TabletopTask task(read_task_file(GetParam()));
  const TaskDefinition& d = task.definition();
  task.configure(test::state_config(d.control_hz, d.max_steps));
  ASSERT_EQ(task.episodes().size(), 24u);
  for (std::size_t index : {std::size_t{0}, std::size_t{13}}) {
    const EpisodeSpec spec = task.episodes()[index];
    Observation observation = task.reset(spec);
    for (const auto& [text, holds] : predicates(d, task.world())) {
      EXPECT_FALSE(holds) << d.name << " configuration " << index << " at reset, " << text;
    }
    auto expert = task.expert();
    expert->reset(spec, 1000 + index);  // the expert seed `gambench expert` gives this configuration
    StepResult step;
    while (!step.done) {
      step = task.step(expert->act(observation));
      observation = step.observation;
    }
    EXPECT_TRUE(step.success_strict) << d.name << " configuration " << index << ": " << step.failure_reason;
    EXPECT_EQ(step.stages_completed, step.stages) << d.name << " configuration " << index;
    for (const auto& [text, holds] : predicates(d, task.world())) {
      EXPECT_TRUE(holds) << d.name << " configuration " << index << " at the end, " << text;
    }
  }
}

void settle(sim::World& world) {
  for (int i = 0; i < 150; ++i) world.step();
}

// The object set upright at (x, y), its bottom `above` over height z.
void set_down(TabletopTask& task, const std::string& object, const Vec3d& at, double above) {
  const double rest_z = task.definition().object(object).rest_z;
  task.world().object(object).set_pose(
      sim::make_transform(Vec3d(at.x(), at.y(), at.z() + rest_z + above), sim::Mat3d::Identity()));
}

// Crafts a state where `p` holds and checks it does; then one just out of it.
void expect_true_then_false_on_crafted_states(TabletopTask& task, const Predicate& p, const std::string& where) {
  sim::World& world = task.world();
  const TaskDefinition& d = task.definition();
  auto set_joint = [&](const std::string& fixture, double q) {
    world.articulated(fixture).set_joint_positions({{d.object(fixture).joint, q}});
  };
  switch (p.kind) {
    case PredicateKind::joint_at_least:
    case PredicateKind::joint_at_most: {
      const auto& joint = d.object(p.object).model.joint(d.object(p.object).joint);
      const bool at_least = p.kind == PredicateKind::joint_at_least;
      set_joint(p.object, at_least ? joint.upper : joint.lower);
      world.step();
      EXPECT_TRUE(evaluate_predicate(p, world).holds) << where << " at the joint's limit";
      set_joint(p.object, p.joint_value + (at_least ? -0.02 : 0.02));
      world.step();
      EXPECT_FALSE(evaluate_predicate(p, world).holds) << where << " 2 cm on the wrong side of its bound";
      return;
    }
    case PredicateKind::at: {
      const Vec3d centre(0.5 * (p.region[0] + p.region[2]), 0.5 * (p.region[1] + p.region[3]), 0);
      set_down(task, p.object, centre, 0.002);
      settle(world);
      EXPECT_TRUE(evaluate_predicate(p, world).holds) << where << " at the region's centre: "
                                                       << evaluate_predicate(p, world).reason;
      set_down(task, p.object, Vec3d(p.region[2] + 0.03, centre.y(), 0), 0.002);
      settle(world);
      EXPECT_FALSE(evaluate_predicate(p, world).holds) << where << " 3 cm past the region's edge";
      return;
    }
    case PredicateKind::on:
    case PredicateKind::in: {
      const ObjectDefinition& support = d.object(p.support);
      const bool into = p.kind == PredicateKind::in;
      const std::string link = support_link(support, into);
      if (support.articulated() && into) {
        set_joint(p.support, support.model.joint(support.joint).upper);  // room in the drawer
        world.step();
      }
      const Vec3d centre = support.articulated() ? world.articulated(p.support).link_pose(link).translation()
                                                 : world.object(p.support).pose().translation();
      const double top = support_height(world, p.support, link, into);
      set_down(task, p.object, Vec3d(centre.x(), centre.y(), top), 0.003);
      settle(world);
      const PredicateState placed = evaluate_predicate(p, world);
      EXPECT_TRUE(placed.holds) << where << " set down on its support: " << placed.reason;
      // Out of it: 2 cm over the gap the rule allows above the support's top (a
      // container's rim).
      const btCollisionObject* collider = scene_collider(world, p.support, link);
      btVector3 low, high;
      collider->getCollisionShape()->getAabb(collider->getWorldTransform(), low, high);
      set_down(task, p.object, Vec3d(centre.x(), centre.y(), high.z()), p.gap_limit + 0.02);
      world.step();  // bounds are brought up to date by a step
      EXPECT_FALSE(evaluate_predicate(p, world).holds) << where << " held " << p.gap_limit + 0.02 << " m over its top";
      return;
    }
  }
}

TEST_P(EveryTask, EachPredicateHoldsAndFailsOnStatesCraftedForIt) {
  TabletopTask task(read_task_file(GetParam()));
  const TaskDefinition& d = task.definition();
  task.configure(test::state_config(d.control_hz, d.max_steps));
  for (std::size_t k = 0; k < d.goal.stages.size(); ++k) {
    for (const auto& p : d.goal.stages[k]) {
      task.reset(task.episodes()[0]);
      expect_true_then_false_on_crafted_states(task, p, d.name + " stage " + std::to_string(k + 1) + ": " + p.text);
    }
  }
}

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
  return std::filesystem::path(info.param).stem().string();
}

INSTANTIATE_TEST_SUITE_P(Shipped, EveryTask, ::testing::ValuesIn(shipped_task_files()), test_name);

}  // namespace
}  // namespace gambench::tabletop
