// [[object]] tables: an asset (URDF) or a primitive, its surface and how it is placed.
#include <cmath>
#include <regex>

#include "readers.hpp"
#include "sim/widowx.hpp"

namespace gambench::tabletop {
namespace {

const std::vector<std::string> kObjectKeys = {"name",     "asset",     "shape",       "size",     "colour",
                                              "mass",     "friction",  "rolling_friction", "spinning_friction",
                                              "restitution", "movable", "rest_z",     "yaw_noise", "position", "joint_start", "stands_on"};

// A URDF beside the task file first, then one under the asset folders.
std::optional<std::filesystem::path> resolve_asset(const std::string& asset, const std::filesystem::path& task_file,
                                                   std::string& error) {
  const std::filesystem::path beside = task_file.parent_path() / asset;
  if (std::filesystem::is_regular_file(beside)) return beside;
  try {
    return sim::asset_path(asset);
  } catch (const std::exception& e) {
    error = "unknown asset '" + asset + "': not found beside the task file (" + beside.string() + ") nor as " +
            e.what();
    return std::nullopt;
  }
}

// Principal moments of a solid primitive of this mass.
Vec3d primitive_inertia(const sim::Geometry& g, double mass) {
  switch (g.type) {
    case sim::GeometryType::box:
      return mass / 12.0 * Vec3d(g.size.y() * g.size.y() + g.size.z() * g.size.z(),
                                 g.size.x() * g.size.x() + g.size.z() * g.size.z(),
                                 g.size.x() * g.size.x() + g.size.y() * g.size.y());
    case sim::GeometryType::cylinder: {
      const double r = g.size.x(), l = g.size.z();
      const double side = mass * (3 * r * r + l * l) / 12.0;
      return Vec3d(side, side, mass * r * r / 2.0);
    }
    default:
      return Vec3d::Constant(0.4 * mass * g.size.x() * g.size.x());
  }
}

std::optional<sim::Geometry> read_primitive(TableReader& object, const std::string& shape) {
  sim::Geometry g;
  std::vector<std::size_t> sizes;
  if (shape == "box") g.type = sim::GeometryType::box, sizes = {3};
  else if (shape == "cylinder") g.type = sim::GeometryType::cylinder, sizes = {2};
  else if (shape == "sphere") g.type = sim::GeometryType::sphere, sizes = {1};
  else {
    object.problem("shape", object.what() + ": shape '" + shape + "' is not one of box, cylinder, sphere");
    return std::nullopt;
  }
  const bool present = object.table().contains("size");
  const auto size = object.reals("size", sizes);
  if (!size) {
    if (!present) {
      object.problem("shape", object.what() + ": a " + shape + " needs 'size' (" +
                                  (shape == "box" ? "[x, y, z] edges" : shape == "cylinder" ? "[radius, length]" : "[radius]") +
                                  ", metres)");
    }
    return std::nullopt;
  }
  for (double s : *size) {
    if (!(s > 0 && s < 1)) {
      object.problem("size", object.what() + ": every size must be in (0, 1) metres");
      return std::nullopt;
    }
  }
  if (shape == "box") g.size = Vec3d((*size)[0], (*size)[1], (*size)[2]);
  else if (shape == "cylinder") g.size = Vec3d((*size)[0], (*size)[0], (*size)[1]);
  else g.size = Vec3d::Constant((*size)[0]);
  return g;
}

sim::UrdfModel primitive_model(const std::string& name, const sim::Geometry& geometry, const Vec4d& colour,
                               double mass) {
  sim::UrdfModel model;
  model.name = name;
  sim::Link link;
  link.name = name;
  link.inertial.origin = sim::Transform::Identity();
  link.inertial.mass = mass;
  link.inertial.diagonal = primitive_inertia(geometry, mass);
  sim::Shape shape{sim::Transform::Identity(), geometry, colour};
  link.visuals.push_back(shape);
  link.collisions.push_back(shape);
  model.links.push_back(link);
  return model;
}

// An asset with one prismatic or revolute joint is an articulated fixture: its base
// stays where it is placed, and goals read the joint.
void read_articulation(TableReader& object, ObjectDefinition& o) {
  std::vector<const sim::Joint*> moving;
  for (const auto& joint : o.model.joints) {
    if (joint.type != sim::JointType::fixed) moving.push_back(&joint);
  }
  if (moving.empty()) {
    if (object.table().contains("joint_start")) object.problem("joint_start", object.what() + ": its asset has no joint");
    return;
  }
  if (moving.size() > 1) {
    return object.problem("asset", object.what() + ": its asset has " + std::to_string(moving.size()) +
                                       " moving joints; an articulated fixture has exactly one");
  }
  const sim::Joint& joint = *moving.front();
  if (joint.type != sim::JointType::prismatic && joint.type != sim::JointType::revolute) {
    return object.problem("asset", object.what() + ": joint '" + joint.name +
                                       "' is continuous; a fixture's joint is prismatic or revolute, with limits");
  }
  if (object.table().contains("movable") && o.movable) {
    object.problem("movable", object.what() + ": an articulated asset is a fixture (its base never moves); "
                                              "remove movable = true");
  }
  if (object.table().contains("mass")) {
    object.problem("mass", object.what() + ": an articulated fixture's masses are its URDF's");
  }
  o.movable = false;
  o.joint = joint.name;
  o.moving_link = joint.child;
  o.joint_start = object.bounded("joint_start", joint.lower, joint.lower, joint.upper);
}

void read_model(TableReader& object, ObjectDefinition& o, const TaskDefinition& task) {
  const auto asset = object.text("asset");
  const auto shape = object.text("shape");
  const auto colour = object.reals("colour", {3, 4});
  const auto mass = object.real("mass");
  if (asset && shape) {
    object.problem("shape", object.what() + ": give either 'asset' or 'shape', not both");
  } else if (asset) {
    std::string error;
    const auto path = resolve_asset(*asset, task.file, error);
    if (!path) return object.problem("asset", object.what() + ": " + error);
    try {
      o.model = sim::load_urdf(*path);
    } catch (const std::exception& e) {
      return object.problem("asset", object.what() + ": " + e.what());
    }
    if (!o.model.warnings.empty()) return object.problem("asset", object.what() + ": " + o.model.warnings.front());
    if (colour) object.problem("colour", object.what() + ": 'colour' is for primitives; an asset has its URDF's");
    read_articulation(object, o);
    if (mass && !o.articulated()) {
      if (!(*mass > 0)) return object.problem("mass", object.what() + ": 'mass' must be positive");
      o.model.links.at(0).inertial.diagonal *= *mass / std::max(o.model.links.at(0).inertial.mass, 1e-9);
      o.model.links.at(0).inertial.mass = *mass;
    }
  } else if (shape) {
    const auto geometry = read_primitive(object, *shape);
    if (!geometry) return;
    Vec4d rgba(0.7, 0.7, 0.7, 1.0);
    if (colour) {
      for (std::size_t i = 0; i < colour->size(); ++i) rgba[static_cast<int>(i)] = std::clamp((*colour)[i], 0.0, 1.0);
    }
    const double kg = mass.value_or(o.movable ? 0.1 : 0.0);
    if (o.movable && !(kg > 0)) return object.problem("mass", object.what() + ": a movable object needs a positive mass");
    o.model = primitive_model(o.name, *geometry, rgba, o.movable ? kg : 0.0);
  } else {
    object.problem("name", object.what() + ": give 'asset' (a URDF) or 'shape' (box, cylinder, sphere)");
  }
}

ObjectDefinition read_object(TableReader& object, const TaskDefinition& task) {
  ObjectDefinition o;
  o.location = object.location();
  o.name = object.required_text("name");
  if (!o.name.empty() && !std::regex_match(o.name, std::regex("[a-z][a-z0-9_]*"))) {
    object.problem("name", "object name '" + o.name + "' must be lower case letters, digits and '_'");
  }
  if (o.name == "robot" || o.name == "table") object.problem("name", "object name '" + o.name + "' is reserved");
  o.movable = object.boolean("movable").value_or(true);
  read_model(object, o, task);
  o.material.friction = object.bounded("friction", 0.8, 0.0, 10.0);
  o.material.rolling_friction = object.bounded("rolling_friction", 0.0, 0.0, 1.0);
  o.material.spinning_friction = object.bounded("spinning_friction", 0.0, 0.0, 1.0);
  o.material.restitution = object.bounded("restitution", 0.0, 0.0, 1.0);
  o.yaw_noise = object.bounded("yaw_noise", 0.0, 0.0, M_PI);
  if (const auto position = object.reals("position", {2, 3})) {
    o.position = Vec3d((*position)[0], (*position)[1], position->size() == 3 ? (*position)[2] : 0.0);
  }
  o.stands_on = object.text("stands_on").value_or("");
  const bool has_rest = object.table().contains("rest_z");
  o.rest_z = object.bounded("rest_z", 0.0, -0.5, 0.5);
  if (!has_rest && !o.model.links.empty()) o.rest_z = -local_bounds(o.model).min.z();
  object.finish(kObjectKeys);
  return o;
}

// stands_on names an earlier fixture with a top, and only a movable object stands on one.
void check_stands_on(const ObjectDefinition& o, const TaskDefinition& task, Problems& problems) {
  if (o.stands_on.empty()) return;
  const int support = task.object_index(o.stands_on);
  if (support < 0) return problems.push_back({o.location, "object '" + o.name + "': stands_on " +
                                                              unknown_object_message(o.stands_on, task)});
  const ObjectDefinition& s = task.objects[static_cast<std::size_t>(support)];
  if (s.movable || !s.stands_on.empty()) {
    problems.push_back({o.location, "object '" + o.name + "': stands_on '" + o.stands_on +
                                        "', which is not a fixture on the table (movable = false)"});
  }
  if (!o.movable) problems.push_back({o.location, "object '" + o.name + "': a fixture stands on the table, not on '" +
                                                      o.stands_on + "'"});
}

}  // namespace

double start_height(const TaskDefinition& task, const ObjectDefinition& o) {
  if (o.stands_on.empty()) return o.rest_z;
  const ObjectDefinition& support = task.object(o.stands_on);
  return support.rest_z + local_bounds(support.model).max.z() + o.rest_z;
}

void read_objects(const toml::table& root, TaskDefinition& task, Problems& problems) {
  const toml::node* node = root.get("object");
  if (node == nullptr) {
    problems.push_back({task.file.string(), "a task needs at least one [[object]]"});
    return;
  }
  if (!node->is_array_of_tables()) {
    problems.push_back({location_of(*node), "'object' must be an array of tables ([[object]])"});
    return;
  }
  for (const auto& item : *node->as_array()) {
    const toml::table& table = *item.as_table();
    const auto written_name = table["name"].value<std::string>();
    TableReader reader(table, written_name ? "object '" + *written_name + "'" : std::string("object"), problems);
    ObjectDefinition o = read_object(reader, task);
    if (task.object_index(o.name) >= 0) {
      problems.push_back({o.location, "a second object named '" + o.name + "'; names must be unique"});
      continue;
    }
    task.objects.push_back(std::move(o));
  }
  for (const auto& o : task.objects) check_stands_on(o, task, problems);
}

LocalBounds shape_bounds(const sim::Shape& shape) {
  LocalBounds b{Vec3d::Constant(1e9), Vec3d::Constant(-1e9)};
  std::vector<Vec3d> points;
  const sim::Geometry& g = shape.geometry;
  if (g.type == sim::GeometryType::mesh && g.mesh) {
    points = g.mesh->vertices;
  } else {
    const double half_z = g.type == sim::GeometryType::sphere ? g.size.z() : 0.5 * g.size.z();
    const Vec3d half = g.type == sim::GeometryType::box ? Vec3d(0.5 * g.size) : Vec3d(g.size.x(), g.size.y(), half_z);
    for (int corner = 0; corner < 8; ++corner) {
      points.emplace_back((corner & 1 ? 1 : -1) * half.x(), (corner & 2 ? 1 : -1) * half.y(),
                          (corner & 4 ? 1 : -1) * half.z());
    }
  }
  for (const Vec3d& p : points) {
    const Vec3d q = shape.origin * p;
    b.min = b.min.cwiseMin(q);
    b.max = b.max.cwiseMax(q);
  }
  return b;
}

std::vector<sim::Shape> collision_shapes(const sim::UrdfModel& model, const std::map<std::string, double>& joints) {
  // Links come parents first, so each joint's parent frame is known before its child's.
  std::map<std::string, sim::Transform> frames{{model.links.at(0).name, sim::Transform::Identity()}};
  for (const auto& joint : model.joints) {
    const auto q = joints.find(joint.name);
    sim::Transform motion = sim::Transform::Identity();
    if (q != joints.end() && joint.type == sim::JointType::prismatic) motion.translation() = q->second * joint.axis;
    if (q != joints.end() && joint.type == sim::JointType::revolute) motion.linear() = Eigen::AngleAxisd(q->second, joint.axis).toRotationMatrix();
    frames[joint.child] = frames.at(joint.parent) * joint.origin * motion;
  }
  std::vector<sim::Shape> shapes;
  for (const auto& link : model.links) {
    for (auto shape : link.collisions) {
      shape.origin = frames.at(link.name) * shape.origin;
      shapes.push_back(std::move(shape));
    }
  }
  return shapes;
}

LocalBounds local_bounds(const sim::UrdfModel& model) {
  const auto shapes = collision_shapes(model);
  if (shapes.empty()) return {Vec3d::Zero(), Vec3d::Zero()};
  LocalBounds b = shape_bounds(shapes.front());
  for (const auto& shape : shapes) {
    const LocalBounds s = shape_bounds(shape);
    b = {b.min.cwiseMin(s.min), b.max.cwiseMax(s.max)};
  }
  return b;
}

}  // namespace gambench::tabletop
