// A URDF file read by urdfdom and checked: every link, joint, inertial, geometry and
// material we simulate or draw, with mesh files resolved to paths and loaded. Anything
// we would have to ignore is refused with the element and file named.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/math.hpp"

namespace gambench::sim {

class UrdfError final : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TriangleMesh {
  std::vector<Vec3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

enum class GeometryType { box, cylinder, sphere, mesh };

struct Geometry {
  GeometryType type = GeometryType::box;
  Vec3d size{0, 0, 0};  // box: full edge lengths; cylinder: (radius, radius, length); sphere: (r, r, r)
  std::filesystem::path mesh_file;
  std::shared_ptr<const TriangleMesh> mesh;  // scaled, in the geometry's frame
};

struct Shape {
  Transform origin;  // in the link frame
  Geometry geometry;
  Vec4d rgba{0.7, 0.7, 0.7, 1.0};  // visuals only
};

struct Inertial {
  Transform origin;      // centre of mass frame in the link frame, axes principal
  double mass = 0.0;
  Vec3d diagonal{0, 0, 0};  // principal moments
};

enum class JointType { fixed, revolute, continuous, prismatic };

struct Mimic {
  std::string joint;
  double multiplier = 1.0;
  double offset = 0.0;
};

struct Joint {
  std::string name;
  JointType type = JointType::fixed;
  std::string parent, child;
  Transform origin;  // child link frame in the parent link frame at q = 0
  Vec3d axis{1, 0, 0};
  double lower = 0, upper = 0;  // enforced for revolute and prismatic
  double effort = 0, velocity = 0;
  double damping = 0, friction = 0;
  std::optional<Mimic> mimic;
};

struct Link {
  std::string name;
  Inertial inertial;
  std::vector<Shape> visuals;
  std::vector<Shape> collisions;
};

struct UrdfModel {
  std::filesystem::path file;
  std::string name;
  std::vector<Link> links;    // root first, then depth-first; parents before children
  std::vector<Joint> joints;  // joints[i] is the joint whose child is links[i + 1]
  std::vector<std::string> warnings;  // elements read but not simulated, for the log

  const Link& link(const std::string& name) const;
  int link_index(const std::string& name) const;  // -1 if absent
  const Joint& joint(const std::string& name) const;
};

// Resolves package://, file:// and relative mesh URIs against the URDF's folder, its
// parents, and each folder of GAMBENCH_ASSET_PATH (':'-separated), then extra_paths.
UrdfModel load_urdf(const std::filesystem::path& file, const std::vector<std::filesystem::path>& extra_paths = {});
UrdfModel parse_urdf(const std::string& xml, const std::filesystem::path& file,
                     const std::vector<std::filesystem::path>& extra_paths = {});

// STL, OBJ, DAE (anything assimp reads), all meshes of the file merged, times scale.
TriangleMesh load_mesh(const std::filesystem::path& file, const Vec3d& scale);

}  // namespace gambench::sim
