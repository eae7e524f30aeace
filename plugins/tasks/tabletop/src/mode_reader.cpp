// [modes]: how an episode's behaviour mode is read from what the arm did: the side of an
// obstacle the carried object passed, the grasp's yaw, or which object went first.
#include <algorithm>
#include <cmath>

#include "readers.hpp"

namespace gambench::tabletop {
namespace {

const std::vector<std::string> kModeKeys = {"kind",  "obstacle", "carried",  "object",
                                            "names", "yaws",     "symmetry", "objects", "container"};

// The keys each kind reads; any other key of kModeKeys is refused for that kind.
const std::map<std::string, std::vector<std::string>> kKindKeys = {
    {"side", {"obstacle", "carried"}},
    {"grasp", {"object", "names", "yaws", "symmetry"}},
    {"order", {"objects", "container"}},
};

std::string object_named(TableReader& modes, const std::string& key, const TaskDefinition& task) {
  const auto name = modes.text(key);
  if (!name) {
    modes.problem("kind", "[modes]: this kind needs " + key + " = \"object\"");
    return "";
  }
  if (task.object_index(*name) < 0) modes.problem(key, "[modes]: " + unknown_object_message(*name, task));
  return *name;
}

void read_side(TableReader& modes, TaskDefinition& task) {
  ModeDefinition& m = task.modes;
  m.obstacle = object_named(modes, "obstacle", task);
  m.carried = object_named(modes, "carried", task);
  m.names = {"left", "right"};
  if (task.object_index(m.obstacle) >= 0 && task.object(m.obstacle).movable) {
    modes.problem("obstacle", "[modes]: the obstacle '" + m.obstacle + "' must be a fixture (movable = false)");
  }
}

void read_grasp(TableReader& modes, TaskDefinition& task) {
  ModeDefinition& m = task.modes;
  m.object = object_named(modes, "object", task);
  m.names = modes.texts("names").value_or(std::vector<std::string>{});
  m.yaws = modes.reals("yaws").value_or(std::vector<double>{});
  m.symmetry = modes.bounded("symmetry", m.symmetry, 0.1, 2 * M_PI);
  if (m.names.size() < 2 || m.names.size() != m.yaws.size()) {
    modes.problem("names", "[modes]: kind = \"grasp\" needs names and yaws, two or more, one yaw per name");
  }
}

void read_order(TableReader& modes, TaskDefinition& task) {
  ModeDefinition& m = task.modes;
  m.names = modes.texts("objects").value_or(std::vector<std::string>{});
  if (m.names.size() < 2) modes.problem("objects", "[modes]: kind = \"order\" needs objects = [two or more]");
  for (const auto& name : m.names) {
    if (task.object_index(name) < 0) modes.problem("objects", "[modes]: " + unknown_object_message(name, task));
  }
  m.container = object_named(modes, "container", task);
}

}  // namespace

void read_modes(TableReader& modes, TaskDefinition& task) {
  const std::string kind = modes.required_text("kind");
  const auto keys = kKindKeys.find(kind);
  if (keys == kKindKeys.end()) {
    if (!kind.empty()) modes.problem("kind", "[modes]: kind is \"side\", \"grasp\" or \"order\", not \"" + kind + "\"");
    return;
  }
  for (const auto& key : kModeKeys) {
    const bool used = key == "kind" || std::find(keys->second.begin(), keys->second.end(), key) != keys->second.end();
    if (!used && modes.table().contains(key)) {
      modes.node(key);
      modes.problem(key, "[modes]: '" + key + "' does not apply to kind = \"" + kind + "\"");
    }
  }
  if (kind == "side") task.modes.kind = ModeKind::side, read_side(modes, task);
  else if (kind == "grasp") task.modes.kind = ModeKind::grasp, read_grasp(modes, task);
  else task.modes.kind = ModeKind::order, read_order(modes, task);
  modes.finish(kModeKeys);
}

}  // namespace gambench::tabletop
