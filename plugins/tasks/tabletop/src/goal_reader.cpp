// [goal]: predicates written as text, "on(spoon, towel)", "in(eggplant, basket, gap=0.06)",
// "at(box, left_zone)", "joint(drawer) >= 0.08", grouped into an ordered sequence of stages.
#include <regex>

#include "readers.hpp"

namespace gambench::tabletop {
namespace {

const std::vector<std::string> kGoalKeys = {"all", "stages", "avoid"};
constexpr double kOnGap = 0.02, kInGap = 0.06;

std::string trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t");
  const auto end = s.find_last_not_of(" \t");
  return begin == std::string::npos ? "" : s.substr(begin, end - begin + 1);
}

std::vector<std::string> split_arguments(const std::string& inside) {
  std::vector<std::string> out;
  std::string current;
  for (char c : inside) {
    if (c == ',') out.push_back(trim(current)), current.clear();
    else current += c;
  }
  out.push_back(trim(current));
  return out;
}

// joint(d) >= v or joint(d) <= v: a bound on an articulated fixture's joint.
std::variant<Predicate, std::string> parse_joint_bound(const std::string& text, const TaskDefinition& task) {
  static const std::regex form(R"(\s*joint\s*\(\s*([^)\s]*)\s*\)\s*(>=|<=)\s*(\S+)\s*)");
  std::smatch m;
  if (!std::regex_match(text, m, form)) return "cannot read '" + text + "'; write joint(fixture) >= value or <= value";
  Predicate p;
  p.text = text;
  p.kind = m[2] == ">=" ? PredicateKind::joint_at_least : PredicateKind::joint_at_most;
  p.object = m[1];
  const std::string bound = m[3];
  try {
    std::size_t used = 0;
    p.joint_value = std::stod(bound, &used);
    if (used != bound.size()) throw std::invalid_argument("trailing text");
  } catch (const std::exception&) {
    return "in '" + text + "': the bound must be a number (metres or radians), not '" + bound + "'";
  }
  if (task.object_index(p.object) < 0) return "in '" + text + "': " + unknown_object_message(p.object, task);
  const ObjectDefinition& o = task.object(p.object);
  if (!o.articulated()) return "in '" + text + "': '" + p.object + "' has no joint (it is not an articulated asset)";
  p.joint = o.joint;
  const sim::Joint& joint = o.model.joint(o.joint);
  if (p.joint_value < joint.lower || p.joint_value > joint.upper) {
    return "in '" + text + "': the bound is outside joint '" + o.joint + "''s limits [" + format_number(joint.lower) +
           ", " + format_number(joint.upper) + "]";
  }
  return p;
}

// The predicate, or an error message saying what is wrong with the text.
std::variant<Predicate, std::string> parse_predicate(const std::string& text, const std::map<std::string, Box2d>& regions,
                                                     const TaskDefinition& task) {
  static const std::regex joint_form(R"(\s*joint\s*\(.*)");
  if (std::regex_match(text, joint_form)) return parse_joint_bound(text, task);
  static const std::regex form(R"(\s*([a-z_]+)\s*\(([^)]*)\)\s*)");
  std::smatch m;
  if (!std::regex_match(text, m, form)) {
    return "cannot read predicate '" + text + "'; write on(a, b), in(a, b), at(a, region), joint(a) >= value";
  }
  Predicate p;
  p.text = text;
  const std::string kind = m[1];
  const std::vector<std::string> args = split_arguments(m[2]);
  if (kind == "on" || kind == "in") {
    p.kind = kind == "on" ? PredicateKind::on : PredicateKind::in;
    p.gap_limit = kind == "on" ? kOnGap : kInGap;
    if (args.size() < 2) return kind + "(...) takes an object and its support: " + kind + "(a, b)";
    p.object = args[0];
    p.support = args[1];
    for (std::size_t i = 2; i < args.size(); ++i) {
      if (args[i] == "exclusive") p.exclusive = true;
      else if (args[i].rfind("gap=", 0) == 0) {
        try {
          p.gap_limit = std::stod(args[i].substr(4));
        } catch (const std::exception&) {
          return "gap= needs a number of metres, not '" + args[i].substr(4) + "'";
        }
      } else {
        return "unknown option '" + args[i] + "' of " + kind + "(...); options: exclusive, gap=<metres>";
      }
    }
  } else if (kind == "at") {
    p.kind = PredicateKind::at;
    if (args.size() != 2) return "at(...) takes an object and a region of [regions]: at(a, zone)";
    p.object = args[0];
    const auto region = regions.find(args[1]);
    if (region == regions.end()) return "at(...): unknown region '" + args[1] + "'; define it under [regions]";
    p.support = args[1];
    p.region = region->second;
  } else {
    return "unknown predicate '" + kind + "'; predicates: on, in, at, joint";
  }
  for (const std::string& name : {p.object, p.kind == PredicateKind::at ? std::string() : p.support}) {
    if (!name.empty() && task.object_index(name) < 0) return "in '" + text + "': " + unknown_object_message(name, task);
  }
  if (p.object == p.support) return "in '" + text + "': an object cannot rest on itself";
  if (task.object(p.object).articulated()) return "in '" + text + "': '" + p.object + "' is a fixed articulated fixture";
  // On a cabinet means on its top (the base link), in it means in its drawer.
  if (p.kind != PredicateKind::at) p.support_link = support_link(task.object(p.support), p.kind == PredicateKind::in);
  return p;
}

std::vector<Predicate> read_stage(const toml::node& node, TableReader& goal, const std::map<std::string, Box2d>& regions,
                                  const TaskDefinition& task) {
  std::vector<Predicate> stage;
  const toml::array* items = node.as_array();
  if (items == nullptr || items->empty()) {
    goal.problems().push_back({location_of(node), "[goal]: a stage is a non-empty array of predicates"});
    return stage;
  }
  for (const auto& item : *items) {
    if (!item.is_string()) {
      goal.problems().push_back({location_of(item), "[goal]: a predicate is a string such as \"on(a, b)\""});
      continue;
    }
    auto parsed = parse_predicate(std::string(*item.value<std::string>()), regions, task);
    if (auto* message = std::get_if<std::string>(&parsed)) {
      goal.problems().push_back({location_of(item), "[goal]: " + *message});
    } else {
      stage.push_back(std::get<Predicate>(parsed));
    }
  }
  return stage;
}

// avoid = ["post"]: fixtures nothing may touch; moving ones would be pushed, not avoided.
void read_avoid(TableReader& goal, TaskDefinition& task) {
  const auto avoid = goal.texts("avoid");
  if (!avoid) return;
  for (const auto& name : *avoid) {
    if (task.object_index(name) < 0) {
      goal.problem("avoid", "[goal]: in 'avoid': " + unknown_object_message(name, task));
    } else if (task.object(name).movable || task.object(name).articulated()) {
      goal.problem("avoid", "[goal]: in 'avoid': '" + name + "' must be a rigid fixture (movable = false)");
    } else {
      task.goal.avoid.push_back(name);
    }
  }
}

}  // namespace

void read_goal(TableReader& goal, const std::map<std::string, Box2d>& regions, TaskDefinition& task) {
  const toml::node* all = goal.node("all");
  const toml::node* stages = goal.node("stages");
  read_avoid(goal, task);
  goal.finish(kGoalKeys);
  if ((all != nullptr) == (stages != nullptr)) {
    return goal.problem("all", "[goal]: give either all = [predicates] (one stage) or stages = [[...], [...]]");
  }
  if (all != nullptr) {
    task.goal.stages.push_back(read_stage(*all, goal, regions, task));
    return;
  }
  if (!stages->is_array() || stages->as_array()->empty()) {
    return goal.problems().push_back({location_of(*stages), "[goal]: 'stages' is an array of stages"});
  }
  for (const auto& stage : *stages->as_array()) task.goal.stages.push_back(read_stage(stage, goal, regions, task));
}

}  // namespace gambench::tabletop
