// [layout]: the evaluation grid (generated or listed) and where random episodes put
// each object. Every grid configuration gives every object an x, y and yaw.
#include <cmath>
#include <limits>

#include "readers.hpp"
#include "tabletop/tabletop_task.hpp"

namespace gambench::tabletop {
namespace {

const std::vector<std::string> kLayoutKeys = {"min_separation", "position_noise", "random", "grid"};
const std::vector<std::string> kGridKeys = {"corner_pairs", "product", "configuration"};
const std::vector<std::string> kCornerKeys = {"objects", "centre", "half_edges", "yaws"};
const std::vector<std::string> kProductKeys = {"object", "centre", "x_offsets", "y_offsets", "yaws"};
const std::vector<std::string> kRandomKeys = {"region", "yaws", "yaw_jitter"};
const std::vector<std::string> kRegionKeys = {"centre", "half"};
constexpr std::size_t kGridSize = 24;
constexpr double kDemoRegionMargin = 0.03;

using Placements = std::map<std::string, Vec3d>;  // object -> x, y, yaw

void add_configuration(TaskDefinition& task, const Placements& moved) {
  task.layout.grid.push_back(placement_episode(task, static_cast<std::uint32_t>(task.layout.grid.size()), moved));
}

bool known_object(TableReader& reader, const std::string& key, const std::string& name, const TaskDefinition& task) {
  if (task.object_index(name) >= 0) return true;
  reader.problem(key, reader.what() + ": " + unknown_object_message(name, task));
  return false;
}

// SimplerEnv's grid: 12 ordered (first, second) pairs of a square's corners, per yaw of
// the first object, per square.
void corner_pairs(TableReader& g, TaskDefinition& task) {
  const auto objects = g.texts("objects");
  const auto centre = g.reals("centre", {2});
  const auto half_edges = g.reals("half_edges");
  const auto yaws = g.reals("yaws");
  g.finish(kCornerKeys);
  if (!objects || !centre || !half_edges || !yaws) {
    return g.problem("objects", g.what() + ": needs objects = [first, second], centre, half_edges and yaws");
  }
  if (objects->size() != 2) return g.problem("objects", g.what() + ": 'objects' names exactly two objects");
  for (const auto& name : *objects) {
    if (!known_object(g, "objects", name, task)) return;
  }
  for (double h : *half_edges) {
    const Vec3d c((*centre)[0], (*centre)[1], 0);
    const std::vector<Vec3d> corners = {c + Vec3d(-h, -h, 0), c + Vec3d(-h, h, 0), c + Vec3d(h, h, 0),
                                        c + Vec3d(h, -h, 0)};
    for (double yaw : *yaws) {
      for (std::size_t s = 0; s < corners.size(); ++s) {
        for (std::size_t t = 0; t < corners.size(); ++t) {
          if (s == t) continue;
          const Placements moved = {{(*objects)[0], Vec3d(corners[s].x(), corners[s].y(), yaw)},
                                    {(*objects)[1], Vec3d(corners[t].x(), corners[t].y(), 0.0)}};
          add_configuration(task, moved);
        }
      }
    }
  }
}

// One object moved by every (yaw, x offset, y offset) around a centre.
void product(TableReader& g, TaskDefinition& task) {
  const auto object = g.text("object");
  const auto centre = g.reals("centre", {2});
  const auto dx = g.reals("x_offsets"), dy = g.reals("y_offsets"), yaws = g.reals("yaws");
  g.finish(kProductKeys);
  if (!object || !centre || !dx || !dy || !yaws) {
    return g.problem("object", g.what() + ": needs object, centre, x_offsets, y_offsets and yaws");
  }
  if (!known_object(g, "object", *object, task)) return;
  for (double yaw : *yaws) {
    for (double x : *dx) {
      for (double y : *dy) {
        const Placements moved = {{*object, Vec3d((*centre)[0] + x, (*centre)[1] + y, yaw)}};
        add_configuration(task, moved);
      }
    }
  }
}

// [[layout.grid.configuration]] tables: object = [x, y] or [x, y, yaw].
void listed(const toml::array& configurations, TaskDefinition& task, Problems& problems) {
  for (const auto& item : configurations) {
    TableReader c(*item.as_table(), "grid configuration " + std::to_string(task.layout.grid.size()), problems);
    Placements moved;
    std::vector<std::string> names;
    for (const auto& [key, value] : c.table()) names.emplace_back(key.str());
    for (const auto& name : names) {
      if (!known_object(c, name, name, task)) {
        c.node(name);
        continue;
      }
      if (const auto p = c.reals(name, {2, 3})) moved[name] = Vec3d((*p)[0], (*p)[1], p->size() == 3 ? (*p)[2] : 0.0);
    }
    add_configuration(task, moved);
  }
}

void read_grid(TableReader& layout, TaskDefinition& task) {
  const toml::table* grid = layout.subtable("grid");
  if (grid == nullptr) {
    if (!layout.table().contains("grid")) layout.problem("grid", "[layout]: the evaluation grid [layout.grid] is required");
    return;
  }
  task.layout.grid_location = location_of(*grid);
  TableReader g(*grid, "[layout.grid]", layout.problems());
  const toml::table* corners = g.subtable("corner_pairs");
  const toml::table* offsets = g.subtable("product");
  const toml::array* list = g.array_of_tables("configuration");
  g.finish(kGridKeys);
  if ((corners != nullptr) + (offsets != nullptr) + (list != nullptr) != 1) {
    return g.problem("corner_pairs", "[layout.grid]: give exactly one of corner_pairs, product, [[configuration]]");
  }
  const std::size_t problems_before = layout.problems().size();
  if (corners != nullptr) {
    TableReader r(*corners, "[layout.grid.corner_pairs]", layout.problems());
    corner_pairs(r, task);
  } else if (offsets != nullptr) {
    TableReader r(*offsets, "[layout.grid.product]", layout.problems());
    product(r, task);
  } else {
    listed(*list, task, layout.problems());
  }
  if (layout.problems().size() == problems_before && task.layout.grid.size() != kGridSize) {
    layout.problems().push_back({task.layout.grid_location, "[layout.grid] makes " + std::to_string(task.layout.grid.size()) +
                                                                " configurations; an evaluation grid has " +
                                                                std::to_string(kGridSize)});
  }
}

// The extent of an object's grid positions, grown so demonstrations surround every
// grid position instead of ending at it; nullopt if the grid never moves it.
std::optional<Box2d> box_around_grid(const TaskDefinition& task, const std::string& object) {
  double inf = std::numeric_limits<double>::infinity();
  Box2d box(inf, inf, -inf, -inf);
  for (const auto& spec : task.layout.grid) {
    const double x = parameter(spec, object + "_x"), y = parameter(spec, object + "_y");
    box = Box2d(std::min(box[0], x), std::min(box[1], y), std::max(box[2], x), std::max(box[3], y));
  }
  if (!moved_by_grid(task, object)) return std::nullopt;
  return box + Box2d(-kDemoRegionMargin, -kDemoRegionMargin, kDemoRegionMargin, kDemoRegionMargin);
}

// region = [xmin, ymin, xmax, ymax], or { centre = [x, y], half = h } for a square.
std::optional<Box2d> read_region(TableReader& r) {
  const toml::node* node = r.table().get("region");
  if (node == nullptr || !node->is_table()) {
    const auto box = r.reals("region", {4});
    if (!box) return std::nullopt;
    return Box2d((*box)[0], (*box)[1], (*box)[2], (*box)[3]);
  }
  r.node("region");
  TableReader square(*node->as_table(), r.what() + " region", r.problems());
  const auto centre = square.reals("centre", {2});
  const double half = square.bounded("half", 0.0, 0.0, 0.5);
  square.finish(kRegionKeys);
  if (!centre) {
    square.problem("centre", square.what() + ": needs centre = [x, y] (and half, metres)");
    return std::nullopt;
  }
  return Box2d((*centre)[0] - half, (*centre)[1] - half, (*centre)[0] + half, (*centre)[1] + half);
}

void read_random(TableReader& layout, TaskDefinition& task) {
  const toml::table* random = layout.subtable("random");
  std::map<std::string, const toml::table*> given;
  if (random != nullptr) {
    TableReader r(*random, "[layout.random]", layout.problems());
    std::vector<std::string> names;
    for (const auto& [key, value] : *random) names.emplace_back(key.str());
    for (const auto& name : names) {
      if (!known_object(r, name, name, task)) {
        r.node(name);
        continue;
      }
      if (const toml::table* t = r.subtable(name)) given[name] = t;
    }
  }
  for (const auto& o : task.objects) {
    RandomPlacement placement;
    placement.object = o.name;
    placement.location = task.layout.grid_location;
    std::optional<Box2d> region = box_around_grid(task, o.name);
    if (const auto found = given.find(o.name); found != given.end()) {
      TableReader r(*found->second, "[layout.random." + o.name + "]", layout.problems());
      placement.location = r.location();
      if (const auto box = read_region(r)) region = box;
      placement.yaws = r.reals("yaws").value_or(std::vector<double>{});
      placement.yaw_jitter = r.bounded("yaw_jitter", placement.yaw_jitter, 0.0, M_PI);
      r.finish(kRandomKeys);
      if (!region) r.problem("region", r.what() + ": the grid never moves '" + o.name + "', so give its 'region'");
    }
    if (!region) continue;  // stays at its position in random episodes too
    if ((*region)[0] > (*region)[2] || (*region)[1] > (*region)[3]) {
      layout.problem("random", "[layout.random." + o.name + "]: region must be [xmin, ymin, xmax, ymax], min <= max");
      continue;
    }
    placement.region = *region;
    task.layout.random.push_back(placement);
  }
}

}  // namespace

bool moved_by_grid(const TaskDefinition& task, const std::string& object) {
  const auto& grid = task.layout.grid;
  for (const auto& spec : grid) {
    if (parameter(spec, object + "_x") != parameter(grid.front(), object + "_x") ||
        parameter(spec, object + "_y") != parameter(grid.front(), object + "_y")) {
      return true;
    }
  }
  return false;
}

void read_layout(TableReader& layout, TaskDefinition& task) {
  task.layout.min_separation = layout.bounded("min_separation", task.layout.min_separation, 0.0, 1.0);
  task.layout.position_noise = layout.bounded("position_noise", task.layout.position_noise, 0.0, 0.05);
  read_grid(layout, task);
  read_random(layout, task);
  layout.finish(kLayoutKeys);
}

}  // namespace gambench::tabletop
