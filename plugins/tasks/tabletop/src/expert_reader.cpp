// [expert]: the scripted demonstrator as a sequence of primitives, with the strategies
// it draws from (via-point side, carry height) and its speed profile.
#include <algorithm>
#include <cmath>

#include "readers.hpp"

namespace gambench::tabletop {
namespace {

const std::vector<std::string> kExpertKeys = {"speed", "warp", "approach_offset", "strategies", "strategy_draw", "step"};
const std::vector<std::string> kStrategyKeys = {"name", "side", "lift", "grasp_turn", "order"};
const std::vector<std::string> kStepKeys = {"pick",         "place",          "push",          "pull",
                                            "handle",       "distance",       "offset",        "on",
                                            "in",           "to",             "grasp_along",   "grasp_height",
                                            "grasp_yaw_offset", "grasp_symmetry", "release_clearance", "push_height",
                                            "detour"};

bool known(TableReader& step, const std::string& key, const std::string& name, const TaskDefinition& task) {
  if (task.object_index(name) >= 0) return true;
  step.problem(key, step.what() + ": " + unknown_object_message(name, task));
  return false;
}

void read_pick(TableReader& step, Primitive& p, const TaskDefinition& task) {
  p.kind = PrimitiveKind::pick;
  p.object = *step.text("pick");
  if (known(step, "pick", p.object, task) && !task.object(p.object).movable) {
    step.problem("pick", step.what() + ": '" + p.object + "' is a fixture (movable = false) and cannot be picked");
  }
  p.grasp_along = step.bounded("grasp_along", 0.0, -0.2, 0.2);
  p.grasp_height = step.bounded("grasp_height", 0.0, -0.1, 0.2);
  p.grasp_yaw_offset = step.bounded("grasp_yaw_offset", 0.0, -M_PI, M_PI);
  p.grasp_symmetry = step.bounded("grasp_symmetry", M_PI, 0.1, 2 * M_PI);
}

void read_place(TableReader& step, Primitive& p, const TaskDefinition& task) {
  p.kind = PrimitiveKind::place;
  p.object = *step.text("place");
  const auto on = step.text("on"), in = step.text("in");
  if (on.has_value() == in.has_value()) {
    return step.problem("place", step.what() + ": place needs exactly one of on = \"support\" or in = \"container\"");
  }
  p.support = on ? *on : *in;
  p.into = in.has_value();
  known(step, "place", p.object, task);
  known(step, on ? "on" : "in", p.support, task);
  p.release_clearance = step.bounded("release_clearance", p.release_clearance, 0.0, 0.1);
  if (const auto offset = step.reals("offset", {2})) {
    if (std::abs((*offset)[0]) > 0.2 || std::abs((*offset)[1]) > 0.2) {
      step.problem("offset", step.what() + ": 'offset' is [dx, dy] within 0.2 m of the support's centre");
    }
    p.place_offset = Eigen::Vector2d((*offset)[0], (*offset)[1]);
  }
  p.detour = step.bounded("detour", 0.0, 0.0, 0.2);
}

void read_push(TableReader& step, Primitive& p, const std::map<std::string, Box2d>& regions, const TaskDefinition& task) {
  p.kind = PrimitiveKind::push;
  p.object = *step.text("push");
  known(step, "push", p.object, task);
  const auto to = step.text("to");
  if (!to) return step.problem("push", step.what() + ": push needs to = \"region\" (a name under [regions])");
  const auto region = regions.find(*to);
  if (region == regions.end()) return step.problem("to", step.what() + ": unknown region '" + *to + "'");
  p.support = *to;
  p.region = region->second;
  p.push_height = step.bounded("push_height", p.push_height, 0.0, 0.1);
}

// pull = "drawer": hold its handle link and move its joint by `distance` (negative shuts).
void read_pull(TableReader& step, Primitive& p, const TaskDefinition& task) {
  p.kind = PrimitiveKind::pull;
  p.object = *step.text("pull");
  const auto handle = step.text("handle");
  const auto distance = step.real("distance");
  if (!known(step, "pull", p.object, task)) return;
  const ObjectDefinition& o = task.object(p.object);
  if (!o.articulated()) {
    return step.problem("pull", step.what() + ": '" + p.object + "' has no joint to pull (not an articulated asset)");
  }
  const auto& links = o.model.links;
  if (!handle) {
    step.problem("pull", step.what() + ": pull needs handle = \"link\", the link of '" + p.object + "' the gripper holds");
  } else if (std::none_of(links.begin(), links.end(), [&](const sim::Link& l) { return l.name == *handle; })) {
    step.problem("handle", step.what() + ": '" + p.object + "' has no link '" + *handle + "'");
  }
  p.handle = handle.value_or("");
  if (!distance) return step.problem("pull", step.what() + ": pull needs distance = metres (or radians) to move the joint");
  p.distance = *distance;
  const sim::Joint& joint = o.model.joint(o.joint);
  if (joint.type != sim::JointType::prismatic) {
    return step.problem("pull", step.what() + ": pull slides a prismatic joint; '" + o.joint + "' is revolute");
  }
  const double end = o.joint_start + p.distance;
  if (p.distance == 0 || end < joint.lower - 1e-9 || end > joint.upper + 1e-9) {
    step.problem("distance", step.what() + ": moving joint '" + o.joint + "' from " + format_number(o.joint_start) +
                                 " by " + format_number(p.distance) + " leaves its limits [" + format_number(joint.lower) +
                                 ", " + format_number(joint.upper) + "] (or does not move it)");
  }
}

void read_steps(const toml::array& steps, const std::map<std::string, Box2d>& regions, TaskDefinition& task,
                Problems& problems) {
  std::string held;
  for (const auto& item : steps) {
    TableReader step(*item.as_table(), "expert step " + std::to_string(task.expert.primitives.size() + 1), problems);
    const int kinds = step.table().contains("pick") + step.table().contains("place") + step.table().contains("push") +
                      step.table().contains("pull");
    Primitive p;
    if (kinds != 1) {
      step.problem("pick", step.what() + ": give exactly one of pick = \"a\", place = \"a\", push = \"a\", pull = \"a\"");
      step.node("pick"), step.node("place"), step.node("push"), step.node("pull");
    } else if (step.text("pick")) {
      read_pick(step, p, task);
      if (!held.empty()) step.problem("pick", step.what() + ": picks '" + p.object + "' while holding '" + held + "'");
      held = p.object;
    } else if (step.text("place")) {
      read_place(step, p, task);
      if (held != p.object) step.problem("place", step.what() + ": places '" + p.object + "', which is not held (pick it first)");
      held.clear();
    } else if (step.text("push")) {
      read_push(step, p, regions, task);
      if (!held.empty()) step.problem("push", step.what() + ": pushes while holding '" + held + "'");
    } else if (step.text("pull")) {
      read_pull(step, p, task);
      if (!held.empty()) step.problem("pull", step.what() + ": pulls while holding '" + held + "'");
    }
    step.finish(kStepKeys);
    task.expert.primitives.push_back(p);
  }
  if (!held.empty()) problems.push_back({task.file.string(), "[expert]: the last step leaves '" + held + "' held; place it"});
}

// order = [3, 4, 1, 2]: the steps, numbered from 1 as written, in the order this strategy
// runs them; they must be each step once, and pick before place in that order too.
std::vector<std::size_t> read_order(TableReader& s) {
  const auto order = s.reals("order");
  if (!order) return {};
  std::vector<std::size_t> steps;
  for (double k : *order) {
    if (k < 1 || k != std::floor(k)) {
      s.problem("order", "strategy: 'order' lists step numbers from 1, not " + format_number(k));
      return {};
    }
    steps.push_back(static_cast<std::size_t>(k) - 1);
  }
  return steps;
}

void check_order(const Strategy& strategy, const std::string& where, TaskDefinition& task, Problems& problems) {
  const auto& steps = task.expert.primitives;
  std::vector<std::size_t> sorted = strategy.order;
  std::sort(sorted.begin(), sorted.end());
  bool permutation = sorted.size() == steps.size();
  for (std::size_t i = 0; permutation && i < sorted.size(); ++i) permutation = sorted[i] == i;
  if (!permutation) {
    problems.push_back({where, "strategy '" + strategy.name + "': 'order' must list each of the " +
                                   std::to_string(steps.size()) + " steps once"});
    return;
  }
  std::string held;
  for (std::size_t k : strategy.order) {
    const Primitive& p = steps[k];
    const bool ok = p.kind == PrimitiveKind::place ? held == p.object : held.empty();
    if (!ok) {
      problems.push_back({where, "strategy '" + strategy.name + "': in its order, step " + std::to_string(k + 1) +
                                     (held.empty() ? " places what is not held" : " comes while '" + held + "' is held")});
      return;
    }
    held = p.kind == PrimitiveKind::pick ? p.object : p.kind == PrimitiveKind::place ? "" : held;
  }
  if (!held.empty()) problems.push_back({where, "strategy '" + strategy.name + "': its order ends holding '" + held + "'"});
}

std::vector<std::string> read_strategies(TableReader& expert, TaskDefinition& task) {
  std::vector<std::string> locations;
  const toml::node* node = expert.node("strategies");
  if (node == nullptr || !node->is_array() || node->as_array()->empty()) {
    expert.problem("strategies", "[expert]: 'strategies' is a non-empty array of {name, side, lift} tables");
    return locations;
  }
  for (const auto& item : *node->as_array()) {
    if (!item.is_table()) {
      expert.problems().push_back({location_of(item), "[expert]: a strategy is a table {name, side, lift}"});
      continue;
    }
    TableReader s(*item.as_table(), "strategy", expert.problems());
    Strategy strategy;
    strategy.name = s.required_text("name");
    const auto side = s.integer("side");
    if (side && (*side < -1 || *side > 1)) s.problem("side", "strategy: 'side' is -1 (right), 0 (straight) or 1 (left)");
    strategy.approach_side = static_cast<int>(side.value_or(0));
    strategy.lift_height = s.bounded("lift", strategy.lift_height, 0.0, 0.3);
    strategy.grasp_turn = s.bounded("grasp_turn", 0.0, -M_PI, M_PI);
    strategy.order = read_order(s);
    s.finish(kStrategyKeys);
    task.expert.strategies.push_back(strategy);
    locations.push_back(location_of(item));
  }
  return locations;
}

}  // namespace

void read_expert(TableReader& expert, const std::map<std::string, Box2d>& regions, TaskDefinition& task) {
  if (const auto speed = expert.reals("speed", {2})) {
    if (!((*speed)[0] > 0 && (*speed)[0] <= (*speed)[1] && (*speed)[1] < 5)) {
      expert.problem("speed", "[expert]: 'speed' is [min, max] with 0 < min <= max < 5");
    } else {
      task.expert.speed_min = (*speed)[0];
      task.expert.speed_max = (*speed)[1];
    }
  }
  task.expert.warp = expert.bounded("warp", task.expert.warp, 0.0, 0.95);
  task.expert.approach_offset = expert.bounded("approach_offset", task.expert.approach_offset, 0.0, 0.2);
  if (const auto draw = expert.text("strategy_draw")) {
    if (*draw != "random" && *draw != "cycle") {
      expert.problem("strategy_draw", "[expert]: 'strategy_draw' is \"random\" or \"cycle\", not \"" + *draw + "\"");
    }
    task.expert.cycle_strategies = *draw == "cycle";
  }
  const std::vector<std::string> strategy_locations = read_strategies(expert, task);
  const toml::array* steps = expert.array_of_tables("step");
  if (steps == nullptr) {
    if (!expert.table().contains("step")) expert.problem("step", "[expert]: needs its steps, [[expert.step]] tables");
  } else {
    read_steps(*steps, regions, task, expert.problems());
    for (std::size_t i = 0; i < strategy_locations.size(); ++i) {
      const Strategy& strategy = task.expert.strategies[i];
      if (!strategy.order.empty()) check_order(strategy, strategy_locations[i], task, expert.problems());
    }
  }
  expert.finish(kExpertKeys);
}

}  // namespace gambench::tabletop
