#include "sim/urdf_model.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <console_bridge/console.h>
#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <urdf_parser/urdf_parser.h>

namespace gambench::sim {
namespace fs = std::filesystem;

namespace {

// urdfdom reports why parsing failed only through console_bridge; keep the messages.
class CapturedLog final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) lines.push_back(text);
  }
  std::vector<std::string> lines;
};

std::mutex parse_mutex;  // console_bridge's handler is process-global

Transform to_transform(const urdf::Pose& pose) {
  Transform t = Transform::Identity();
  t.translation() = Vec3d(pose.position.x, pose.position.y, pose.position.z);
  t.linear() = Quatd(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z).normalized().toRotationMatrix();
  return t;
}

std::vector<fs::path> search_roots(const fs::path& file, const std::vector<fs::path>& extra) {
  std::vector<fs::path> roots;
  for (fs::path dir = fs::absolute(file).parent_path(); !dir.empty(); dir = dir.parent_path()) {
    roots.push_back(dir);
    if (dir == dir.root_path()) break;
  }
  if (const char* env = std::getenv("GAMBENCH_ASSET_PATH")) {
    std::stringstream stream(env);
    std::string item;
    while (std::getline(stream, item, ':')) {
      if (!item.empty()) roots.emplace_back(item);
    }
  }
  roots.insert(roots.end(), extra.begin(), extra.end());
  return roots;
}

fs::path resolve_uri(const std::string& uri, const fs::path& file, const std::vector<fs::path>& extra,
                     const std::string& element) {
  const std::string package = "package://";
  const std::string file_scheme = "file://";
  std::vector<fs::path> candidates;
  if (uri.rfind(package, 0) == 0) {
    // package://<name>/<rest>: <root>/<name>/<rest>, or <root>/<rest> where the URDF
    // sits inside the package itself.
    const std::string rest = uri.substr(package.size());
    const auto slash = rest.find('/');
    const std::string inside = slash == std::string::npos ? rest : rest.substr(slash + 1);
    for (const auto& root : search_roots(file, extra)) {
      candidates.push_back(root / rest);
      candidates.push_back(root / inside);
    }
  } else if (uri.rfind(file_scheme, 0) == 0) {
    candidates.emplace_back(uri.substr(file_scheme.size()));
  } else if (uri.find("://") != std::string::npos) {
    throw UrdfError(file.string() + ": " + element + ": unsupported URI scheme in '" + uri + "'");
  } else if (fs::path(uri).is_absolute()) {
    candidates.emplace_back(uri);
  } else {
    candidates.push_back(fs::absolute(file).parent_path() / uri);
    for (const auto& root : search_roots(file, extra)) candidates.push_back(root / uri);
  }
  for (const auto& candidate : candidates) {
    if (fs::is_regular_file(candidate)) return fs::weakly_canonical(candidate);
  }
  std::string tried;
  for (std::size_t i = 0; i < candidates.size() && i < 6; ++i) tried += "\n  tried " + candidates[i].string();
  throw UrdfError(file.string() + ": " + element + ": mesh '" + uri + "' not found (set GAMBENCH_ASSET_PATH)" + tried);
}

Geometry convert_geometry(const urdf::GeometrySharedPtr& geometry, const fs::path& file,
                          const std::vector<fs::path>& extra, const std::string& element) {
  if (!geometry) throw UrdfError(file.string() + ": " + element + ": has no geometry");
  Geometry out;
  switch (geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(*geometry);
      out.type = GeometryType::box;
      out.size = Vec3d(box.dim.x, box.dim.y, box.dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(*geometry);
      out.type = GeometryType::cylinder;
      out.size = Vec3d(cylinder.radius, cylinder.radius, cylinder.length);
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& sphere = static_cast<const urdf::Sphere&>(*geometry);
      out.type = GeometryType::sphere;
      out.size = Vec3d(sphere.radius, sphere.radius, sphere.radius);
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(*geometry);
      out.type = GeometryType::mesh;
      out.mesh_file = resolve_uri(mesh.filename, file, extra, element);
      out.size = Vec3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      try {
        out.mesh = std::make_shared<TriangleMesh>(load_mesh(out.mesh_file, out.size));
      } catch (const UrdfError& e) {
        throw UrdfError(file.string() + ": " + element + ": " + e.what());
      }
      break;
    }
    default:
      throw UrdfError(file.string() + ": " + element + ": unsupported geometry type");
  }
  if (out.type != GeometryType::mesh && (out.size.array() <= 0).any()) {
    throw UrdfError(file.string() + ": " + element + ": geometry dimensions must be positive");
  }
  return out;
}

Inertial convert_inertial(const urdf::InertialSharedPtr& inertial) {
  Inertial out;
  out.origin = Transform::Identity();
  if (!inertial) return out;
  Mat3d tensor;
  tensor << inertial->ixx, inertial->ixy, inertial->ixz, inertial->ixy, inertial->iyy, inertial->iyz, inertial->ixz,
      inertial->iyz, inertial->izz;
  // Bullet wants principal moments: rotate the inertial frame onto the principal axes.
  Eigen::SelfAdjointEigenSolver<Mat3d> solver(tensor);
  Mat3d axes = solver.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) *= -1;
  out.origin = to_transform(inertial->origin);
  out.origin.linear() = out.origin.linear() * axes;
  out.mass = inertial->mass;
  out.diagonal = solver.eigenvalues().cwiseMax(0.0);
  return out;
}

}  // namespace

TriangleMesh load_mesh(const fs::path& file, const Vec3d& scale) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices);
  if (scene == nullptr) throw UrdfError("cannot read mesh " + file.string() + ": " + importer.GetErrorString());
  TriangleMesh mesh;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    const int base = static_cast<int>(mesh.vertices.size());
    for (unsigned v = 0; v < part->mNumVertices; ++v) {
      const aiVector3D& p = part->mVertices[v];
      mesh.vertices.emplace_back(p.x * scale.x(), p.y * scale.y(), p.z * scale.z());
    }
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by triangulation
      mesh.triangles.push_back({base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                                base + static_cast<int>(face.mIndices[2])});
    }
  }
  if (mesh.triangles.empty()) throw UrdfError("mesh " + file.string() + " has no triangles");
  return mesh;
}

UrdfModel parse_urdf(const std::string& xml, const fs::path& file, const std::vector<fs::path>& extra) {
  urdf::ModelInterfaceSharedPtr model;
  {
    std::lock_guard<std::mutex> lock(parse_mutex);
    CapturedLog log;
    console_bridge::useOutputHandler(&log);
    model = urdf::parseURDF(xml);
    console_bridge::restorePreviousOutputHandler();
    if (!model) {
      std::string reason;
      for (const auto& line : log.lines) reason += (reason.empty() ? "" : "; ") + line;
      throw UrdfError(file.string() + ": not a valid URDF: " + (reason.empty() ? "urdfdom gave no reason" : reason));
    }
  }
  UrdfModel out;
  out.file = file;
  out.name = model->getName();
  // Elements for other simulators and real controllers: reported, not simulated.
  for (const char* element : {"<transmission", "<gazebo", "<safety_controller", "<calibration"}) {
    if (xml.find(element) != std::string::npos) {
      out.warnings.push_back(file.string() + ": " + std::string(element + 1) +
                             " elements are not simulated by gambench and have no effect");
    }
  }
  // Depth-first from the root so that every parent precedes its children.
  std::vector<urdf::LinkConstSharedPtr> stack{model->getRoot()};
  while (!stack.empty()) {
    const auto link = stack.back();
    stack.pop_back();
    const std::string where = "link '" + link->name + "'";
    Link converted;
    converted.name = link->name;
    converted.inertial = convert_inertial(link->inertial);
    for (std::size_t i = 0; i < link->visual_array.size(); ++i) {
      const auto& visual = link->visual_array[i];
      const std::string element = where + " <visual> " + std::to_string(i);
      Shape shape{to_transform(visual->origin), convert_geometry(visual->geometry, file, extra, element), {}};
      // A visual may name a material defined at robot level; resolve it there.
      urdf::MaterialSharedPtr material = visual->material;
      if (!visual->material_name.empty() && model->getMaterial(visual->material_name)) {
        material = model->getMaterial(visual->material_name);
      }
      if (material) {
        if (!material->texture_filename.empty()) {
          throw UrdfError(file.string() + ": " + element + ": material '" + material->name +
                          "' uses a texture, which gambench does not draw");
        }
        const auto& c = material->color;
        shape.rgba = Vec4d(c.r, c.g, c.b, c.a);
      }
      converted.visuals.push_back(std::move(shape));
    }
    for (std::size_t i = 0; i < link->collision_array.size(); ++i) {
      const auto& collision = link->collision_array[i];
      const std::string element = where + " <collision> " + std::to_string(i);
      converted.collisions.push_back({to_transform(collision->origin),
                                      convert_geometry(collision->geometry, file, extra, element), {}});
    }
    if (const auto& joint = link->parent_joint) {
      const std::string element = "joint '" + joint->name + "'";
      Joint j;
      j.name = joint->name;
      j.parent = joint->parent_link_name;
      j.child = joint->child_link_name;
      j.origin = to_transform(joint->parent_to_joint_origin_transform);
      j.axis = Vec3d(joint->axis.x, joint->axis.y, joint->axis.z);
      switch (joint->type) {
        case urdf::Joint::FIXED: j.type = JointType::fixed; break;
        case urdf::Joint::REVOLUTE: j.type = JointType::revolute; break;
        case urdf::Joint::CONTINUOUS: j.type = JointType::continuous; break;
        case urdf::Joint::PRISMATIC: j.type = JointType::prismatic; break;
        case urdf::Joint::FLOATING:
          throw UrdfError(file.string() + ": " + element + ": floating joints are not supported");
        case urdf::Joint::PLANAR:
          throw UrdfError(file.string() + ": " + element + ": planar joints are not supported");
        default:
          throw UrdfError(file.string() + ": " + element + ": unknown joint type");
      }
      if (j.type != JointType::fixed) {
        if (j.axis.norm() < 1e-9) throw UrdfError(file.string() + ": " + element + ": axis has zero length");
        j.axis.normalize();
        if (converted.inertial.mass <= 0) {
          throw UrdfError(file.string() + ": " + element + ": moves link '" + link->name +
                          "', which has no <inertial> mass");
        }
      }
      if (joint->limits) {
        j.lower = joint->limits->lower;
        j.upper = joint->limits->upper;
        j.effort = joint->limits->effort;
        j.velocity = joint->limits->velocity;
      }
      if ((j.type == JointType::revolute || j.type == JointType::prismatic) && !(j.lower <= j.upper)) {
        throw UrdfError(file.string() + ": " + element + ": <limit> lower " + std::to_string(j.lower) +
                        " is above upper " + std::to_string(j.upper));
      }
      if (joint->dynamics) {
        j.damping = joint->dynamics->damping;
        j.friction = joint->dynamics->friction;
        if (j.damping != 0) {
          out.warnings.push_back(file.string() + ": " + element +
                                 ": <dynamics> damping is not simulated (joint motors damp motion; friction is)");
        }
      }
      if (joint->mimic) j.mimic = Mimic{joint->mimic->joint_name, joint->mimic->multiplier, joint->mimic->offset};
      out.joints.push_back(std::move(j));
    }
    out.links.push_back(std::move(converted));
    // Push children in reverse so they come out in file order.
    for (auto child = link->child_links.rbegin(); child != link->child_links.rend(); ++child) stack.push_back(*child);
  }
  for (const auto& joint : out.joints) {
    if (joint.mimic && std::none_of(out.joints.begin(), out.joints.end(),
                                    [&](const Joint& j) { return j.name == joint.mimic->joint; })) {
      throw UrdfError(file.string() + ": joint '" + joint.name + "': <mimic> names unknown joint '" +
                      joint.mimic->joint + "'");
    }
  }
  return out;
}

UrdfModel load_urdf(const fs::path& file, const std::vector<fs::path>& extra) {
  std::ifstream in(file);
  if (!in) throw UrdfError(file.string() + ": cannot open");
  std::stringstream text;
  text << in.rdbuf();
  return parse_urdf(text.str(), file, extra);
}

const Link& UrdfModel::link(const std::string& link_name) const {
  const int index = link_index(link_name);
  if (index < 0) throw UrdfError(file.string() + ": no link '" + link_name + "'");
  return links[static_cast<std::size_t>(index)];
}

int UrdfModel::link_index(const std::string& link_name) const {
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == link_name) return static_cast<int>(i);
  }
  return -1;
}

const Joint& UrdfModel::joint(const std::string& joint_name) const {
  for (const auto& j : joints) {
    if (j.name == joint_name) return j;
  }
  throw UrdfError(file.string() + ": no joint '" + joint_name + "'");
}

}  // namespace gambench::sim
