// The parts of the task file reader, one section each; all add to one problem list.
#pragma once

#include <map>

#include "table_reader.hpp"
#include "tabletop/task_definition.hpp"

namespace gambench::tabletop {

void read_objects(const toml::table& root, TaskDefinition& task, Problems& problems);
void read_layout(TableReader& layout, TaskDefinition& task);
void read_goal(TableReader& goal, const std::map<std::string, Box2d>& regions, TaskDefinition& task);
void read_expert(TableReader& expert, const std::map<std::string, Box2d>& regions, TaskDefinition& task);
void read_modes(TableReader& modes, TaskDefinition& task);
// Reach of every placement (grid, fixed positions, random regions) and overlap at reset.
void check_placements(const TaskDefinition& task, Problems& problems);

// The collision geometry bounds in the object's frame: every link, its joints at zero.
struct LocalBounds {
  Vec3d min, max;
};
LocalBounds local_bounds(const sim::UrdfModel& model);
// Every link's collision shapes in the object's frame, its joints at zero unless `joints`
// gives their positions.
std::vector<sim::Shape> collision_shapes(const sim::UrdfModel& model, const std::map<std::string, double>& joints = {});
LocalBounds shape_bounds(const sim::Shape& shape);  // one collision shape's, in the link frame

// Whether the evaluation grid puts the object in more than one place.
bool moved_by_grid(const TaskDefinition& task, const std::string& object);

// Where an object's frame stands at reset: its rest_z on the table, or on its fixture's top.
double start_height(const TaskDefinition& task, const ObjectDefinition& o);

// A number for messages, to 3 significant digits: "0.13".
std::string format_number(double value);

// "unknown object 'x'; the file's objects: a, b" (with a nearest-name suggestion).
std::string unknown_object_message(const std::string& name, const TaskDefinition& task);

}  // namespace gambench::tabletop
