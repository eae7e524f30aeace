#include "sim/wrist_camera.hpp"

#include <cmath>

namespace gambench::sim {

Camera wrist_camera(const Transform& tool, int width, int height, const WristMount& mount) {
  const Vec3d approach = tool.linear().col(0), side = tool.linear().col(2);
  const Vec3d centre = tool.translation();
  const Vec3d eye = centre - mount.behind * approach + mount.aside * side;
  Camera camera;
  // The image's up is the tool's z, so turning the wrist turns the picture.
  camera.pose = Camera::look_at(eye, centre + mount.look_ahead * approach, side);
  camera.width = width;
  camera.height = height;
  camera.fx = camera.fy = 0.5 * width / std::tan(0.5 * mount.horizontal_fov_degrees * M_PI / 180.0);
  camera.cx = 0.5 * width;
  camera.cy = 0.5 * height;
  return camera;
}

}  // namespace gambench::sim
