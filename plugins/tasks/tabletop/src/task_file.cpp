#include "tabletop/task_file.hpp"

#include <fstream>
#include <gambench/suggest.hpp>
#include <regex>
#include <sstream>

#include "readers.hpp"

namespace gambench::tabletop {
namespace {

const std::vector<std::string> kTopKeys = {"task", "object", "layout", "regions", "goal", "expert", "modes"};
const std::vector<std::string> kTaskKeys = {"name", "instruction", "max_steps", "control_hz", "suite"};

void read_header(TableReader& header, TaskDefinition& task) {
  task.name = header.required_text("name");
  if (!task.name.empty() && !std::regex_match(task.name, std::regex("[a-z][a-z0-9_]*"))) {
    header.problem("name", "task name '" + task.name + "' must be lower case letters, digits and '_'");
  }
  task.instruction = header.required_text("instruction");
  if (const auto suite = header.text("suite")) task.suite = *suite;
  if (const auto steps = header.integer("max_steps")) {
    if (*steps < 1 || *steps > 10000) header.problem("max_steps", "[task]: 'max_steps' must be in [1, 10000]");
    else task.max_steps = static_cast<int>(*steps);
  }
  task.control_hz = header.bounded("control_hz", task.control_hz, 0.5, 100.0);
  header.finish(kTaskKeys);
}

std::map<std::string, Box2d> read_regions(TableReader& regions) {
  std::map<std::string, Box2d> out;
  std::vector<std::string> names;
  for (const auto& [key, value] : regions.table()) names.emplace_back(key.str());
  for (const auto& name : names) {
    const auto box = regions.reals(name, {4});
    if (!box) continue;
    if ((*box)[0] > (*box)[2] || (*box)[1] > (*box)[3]) {
      regions.problem(name, "[regions]: '" + name + "' must be [xmin, ymin, xmax, ymax] with min <= max");
      continue;
    }
    out[name] = Box2d((*box)[0], (*box)[1], (*box)[2], (*box)[3]);
  }
  return out;
}

void read_root(const toml::table& root, TaskDefinition& task, Problems& problems) {
  TableReader top(root, "task file", problems);
  const toml::table* header = top.subtable("task");
  if (header == nullptr && !root.contains("task")) problems.push_back({top.location(), "the [task] table is required"});
  if (header != nullptr) {
    TableReader reader(*header, "[task]", problems);
    read_header(reader, task);
  }
  top.node("object");
  read_objects(root, task, problems);
  std::map<std::string, Box2d> regions;
  if (const toml::table* table = top.subtable("regions")) {
    TableReader reader(*table, "[regions]", problems);
    regions = read_regions(reader);
  }
  for (const char* section : {"layout", "goal", "expert"}) {
    const toml::table* table = top.subtable(section);
    if (table == nullptr) {
      if (!root.contains(section)) problems.push_back({top.location(), std::string("the [") + section + "] table is required"});
      continue;
    }
    TableReader reader(*table, std::string("[") + section + "]", problems);
    if (std::string(section) == "layout") read_layout(reader, task);
    else if (std::string(section) == "goal") read_goal(reader, regions, task);
    else read_expert(reader, regions, task);
  }
  if (const toml::table* table = top.subtable("modes")) {
    TableReader reader(*table, "[modes]", problems);
    read_modes(reader, task);
  }
  top.finish(kTopKeys);
}

}  // namespace

const ObjectDefinition& TaskDefinition::object(const std::string& object_name) const {
  const int i = object_index(object_name);
  if (i < 0) throw std::invalid_argument("task '" + name + "' has no object '" + object_name + "'");
  return objects[static_cast<std::size_t>(i)];
}

int TaskDefinition::object_index(const std::string& object_name) const {
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].name == object_name) return static_cast<int>(i);
  }
  return -1;
}

std::string support_link(const ObjectDefinition& support, bool into) {
  if (!support.articulated()) return "";
  return into ? support.moving_link : support.model.links.at(0).name;
}

EpisodeSpec placement_episode(const TaskDefinition& task, std::uint32_t index, const std::map<std::string, Vec3d>& placed) {
  EpisodeSpec spec;
  spec.task = task.name;
  spec.index = index;
  for (const auto& o : task.objects) {
    const auto found = placed.find(o.name);
    const Vec3d p = found != placed.end() ? found->second : o.position.value_or(Vec3d::Zero());
    spec.parameters.push_back({o.name + "_x", p.x()});
    spec.parameters.push_back({o.name + "_y", p.y()});
    spec.parameters.push_back({o.name + "_yaw", p.z()});
  }
  return spec;
}

std::string unknown_object_message(const std::string& name, const TaskDefinition& task) {
  std::vector<std::string> names;
  for (const auto& o : task.objects) names.push_back(o.name);
  std::string message = "unknown object '" + name + "'";
  if (const auto suggestion = nearest(name, names)) message += "; did you mean '" + *suggestion + "'?";
  std::string all;
  for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
  return message + " (the file's objects: " + (all.empty() ? "none" : all) + ")";
}

TaskDefinition parse_task_text(std::string_view text, const std::filesystem::path& file) {
  toml::table root;
  try {
    root = toml::parse(text, file.string());
  } catch (const toml::parse_error& e) {
    const auto& region = e.source();
    throw TaskFileError({{file.string() + ":" + std::to_string(region.begin.line) + ":" +
                              std::to_string(region.begin.column),
                          "TOML syntax error: " + std::string(e.description())}});
  }
  TaskDefinition task;
  task.file = file;
  task.suite = file.parent_path().filename().string();
  Problems problems;
  read_root(root, task, problems);
  if (problems.empty()) check_placements(task, problems);
  if (!problems.empty()) throw TaskFileError(std::move(problems));
  return task;
}

TaskDefinition read_task_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw TaskFileError({{file.string(), "cannot read the task file (missing or unreadable)"}});
  std::ostringstream text;
  text << in.rdbuf();
  return parse_task_text(text.str(), file);
}

}  // namespace gambench::tabletop
