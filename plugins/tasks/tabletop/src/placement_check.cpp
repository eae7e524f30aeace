// What a task file cannot be allowed to say even when every key is well formed: an
// object the arm cannot reach, or two objects in the same place at reset.
#include <algorithm>
#include <array>
#include <limits>
#include <map>
#include <regex>
#include <cmath>
#include <sstream>

#include "readers.hpp"
#include "tabletop/tabletop_task.hpp"
#include "tabletop/task_file.hpp"

namespace gambench::tabletop {
namespace {

// Footprints may touch and overlap this little: put_carrot's tip lies 5 mm over the
// plate's rim in four of SimplerEnv's configurations, and settles at reset.
constexpr double kOverlapTolerance = 0.01;

std::string format_xy(double x, double y) { return "(" + format_number(x) + ", " + format_number(y) + ")"; }

std::string reach_problem(const std::string& object, double x, double y) {
  const double r = std::hypot(x, y);
  if (r >= kMinReach && r <= kMaxReach) return "";
  std::ostringstream out;
  out.precision(3);
  out << "object '" << object << "' at " << format_xy(x, y) << " is " << r << " m from the arm's base, outside its reach ["
      << kMinReach << ", " << kMaxReach << "] m";
  return out.str();
}

// A collision shape's footprint in the table plane: a disc (a sphere, a cylinder
// standing upright) or an oriented rectangle (anything else, from its bounds).
struct Footprint {
  bool disc = false;
  Eigen::Vector2d centre, axis_x, axis_y;
  double half_x = 0, half_y = 0, radius = 0;
};

std::vector<Footprint> footprints(const ObjectDefinition& o, double x, double y, double yaw) {
  const Eigen::Rotation2Dd turn(yaw);
  const Eigen::Vector2d at(x, y);
  std::vector<Footprint> out;
  // Where it stands at reset: a drawer that starts open takes its open footprint.
  std::map<std::string, double> joints;
  if (o.articulated()) joints[o.joint] = o.joint_start;
  for (const auto& shape : collision_shapes(o.model, joints)) {
    const sim::Geometry& g = shape.geometry;
    const bool upright = std::abs(shape.origin.linear()(2, 2)) > 0.99;
    Footprint f;
    if (g.type == sim::GeometryType::sphere || (g.type == sim::GeometryType::cylinder && upright)) {
      f.disc = true;
      f.radius = g.size.x();
      f.centre = at + turn * shape.origin.translation().head<2>();
    } else {
      const LocalBounds b = shape_bounds(shape);
      f.centre = at + turn * Eigen::Vector2d(0.5 * (b.min + b.max).head<2>());
      f.axis_x = turn * Eigen::Vector2d::UnitX();
      f.axis_y = turn * Eigen::Vector2d::UnitY();
      f.half_x = 0.5 * (b.max.x() - b.min.x());
      f.half_y = 0.5 * (b.max.y() - b.min.y());
    }
    out.push_back(f);
  }
  return out;
}

// How far two footprints overlap (<= 0: apart): the separating-axis depth for two
// rectangles, the radius minus the distance for a disc.
double overlap_depth(const Footprint& a, const Footprint& b) {
  if (a.disc && b.disc) return a.radius + b.radius - (a.centre - b.centre).norm();
  if (a.disc || b.disc) {
    const Footprint& disc = a.disc ? a : b;
    const Footprint& rect = a.disc ? b : a;
    const Eigen::Vector2d d = disc.centre - rect.centre;
    const Eigen::Vector2d local(std::clamp(d.dot(rect.axis_x), -rect.half_x, rect.half_x),
                                std::clamp(d.dot(rect.axis_y), -rect.half_y, rect.half_y));
    const Eigen::Vector2d nearest = rect.centre + local.x() * rect.axis_x + local.y() * rect.axis_y;
    return disc.radius - (disc.centre - nearest).norm();
  }
  double depth = std::numeric_limits<double>::infinity();
  const Eigen::Vector2d d = b.centre - a.centre;
  for (const Eigen::Vector2d& axis : {a.axis_x, a.axis_y, b.axis_x, b.axis_y}) {
    const double ra = a.half_x * std::abs(a.axis_x.dot(axis)) + a.half_y * std::abs(a.axis_y.dot(axis));
    const double rb = b.half_x * std::abs(b.axis_x.dot(axis)) + b.half_y * std::abs(b.axis_y.dot(axis));
    depth = std::min(depth, ra + rb - std::abs(d.dot(axis)));
  }
  return depth;
}

double overlap_depth(const std::vector<Footprint>& a, const std::vector<Footprint>& b) {
  double depth = -std::numeric_limits<double>::infinity();
  for (const auto& fa : a) {
    for (const auto& fb : b) depth = std::max(depth, overlap_depth(fa, fb));
  }
  return depth;
}

void check_configuration(const TaskDefinition& task, const EpisodeSpec& spec, Problems& problems) {
  const std::string where = task.layout.grid_location;
  const std::string config = "grid configuration " + std::to_string(spec.index) + ": ";
  std::vector<std::vector<Footprint>> feet;
  std::vector<Eigen::Vector2d> at;
  for (const auto& o : task.objects) {
    const double x = parameter(spec, o.name + "_x"), y = parameter(spec, o.name + "_y");
    if (const std::string reach = reach_problem(o.name, x, y); !reach.empty()) problems.push_back({where, config + reach});
    feet.push_back(footprints(o, x, y, parameter(spec, o.name + "_yaw")));
    at.emplace_back(x, y);
  }
  for (std::size_t i = 0; i < task.objects.size(); ++i) {
    for (std::size_t j = i + 1; j < task.objects.size(); ++j) {
      const auto& a = task.objects[i];
      const auto& b = task.objects[j];
      if (a.stands_on == b.name || b.stands_on == a.name) continue;  // one stands on the other
      const double depth = overlap_depth(feet[i], feet[j]);
      if (depth <= kOverlapTolerance) continue;
      std::ostringstream by;
      by.precision(2);
      by << 100 * depth;
      problems.push_back({where, config + "objects '" + task.objects[i].name + "' at " + format_xy(at[i].x(), at[i].y()) +
                                     " and '" + task.objects[j].name + "' at " + format_xy(at[j].x(), at[j].y()) +
                                     " overlap at reset (by " + by.str() + " cm in the table plane)"});
    }
  }
}

// One line for a problem that recurs unchanged across configurations (two fixtures
// the grid never moves overlap in all 24): the first, with how many more repeat it.
void merge_repeats(Problems& problems, std::size_t from) {
  static const std::regex prefix("grid configuration [0-9]+: ");
  std::vector<TaskFileProblem> merged;
  std::vector<int> repeats;
  std::map<std::string, std::size_t> seen;
  for (std::size_t k = from; k < problems.size(); ++k) {
    const std::string key = problems[k].location + "|" + std::regex_replace(problems[k].message, prefix, "");
    const auto found = seen.find(key);
    if (found != seen.end()) {
      ++repeats[found->second];
      continue;
    }
    seen.emplace(key, merged.size());
    merged.push_back(problems[k]);
    repeats.push_back(0);
  }
  for (std::size_t k = 0; k < merged.size(); ++k) {
    if (repeats[k] > 0) merged[k].message += " (and in " + std::to_string(repeats[k]) + " more configurations)";
  }
  problems.resize(from);
  problems.insert(problems.end(), merged.begin(), merged.end());
}

}  // namespace

std::string format_number(double value) {
  std::ostringstream out;
  out.precision(3);
  out << value;
  return out.str();
}

void check_placements(const TaskDefinition& task, Problems& problems) {
  if (task.layout.grid.empty()) return;
  for (const auto& o : task.objects) {
    if (!o.position && !moved_by_grid(task, o.name)) {
      problems.push_back({o.location, "object '" + o.name + "': the grid does not place it, so give its 'position'"});
    }
  }
  if (!problems.empty()) return;
  const std::size_t before = problems.size();
  for (const auto& spec : task.layout.grid) check_configuration(task, spec, problems);
  merge_repeats(problems, before);
  for (const auto& r : task.layout.random) {
    const std::array<std::array<double, 2>, 4> corners = {{{r.region[0], r.region[1]}, {r.region[0], r.region[3]},
                                                           {r.region[2], r.region[1]}, {r.region[2], r.region[3]}}};
    for (const auto& [x, y] : corners) {
      if (const std::string reach = reach_problem(r.object, x, y); !reach.empty()) {
        problems.push_back({r.location, "random region: " + reach});
        break;
      }
    }
  }
}

}  // namespace gambench::tabletop
