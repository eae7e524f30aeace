#include <gtest/gtest.h>

#include "sim/wrist_camera.hpp"

namespace gambench::sim {
namespace {

Transform tool_at(const Vec3d& position, const Vec3d& axis, double angle) {
  return make_transform(position, Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix());
}

Vec3d in_camera(const Camera& camera, const Vec3d& world_point) { return camera.pose.inverse() * world_point; }

TEST(WristCamera, IsFixedToTheToolWhereverTheToolGoes) {
  const Transform a = tool_at({0.3, -0.1, 0.2}, {0.2, 1.0, 0.1}, 1.4);
  const Transform b = tool_at({0.1, 0.25, 0.05}, {1.0, -0.3, 0.4}, -2.2);
  const Transform mount_a = a.inverse() * wrist_camera(a, 96, 96).pose;
  const Transform mount_b = b.inverse() * wrist_camera(b, 96, 96).pose;
  EXPECT_TRUE(mount_a.isApprox(mount_b, 1e-9));
}

TEST(WristCamera, LooksAlongTheApproachAxisAndSeesTheFingertips) {
  const Transform tool = tool_at({0.3, 0.0, 0.15}, {0.0, 1.0, 0.0}, M_PI / 2);  // x pointing down
  const WristMount mount;
  const Camera camera = wrist_camera(tool, 128, 96, mount);
  EXPECT_GT(camera.pose.linear().col(2).dot(tool.linear().col(0)), 0.9);
  // The aim point lands on the principal point; the tool centre point is in view.
  const Vec3d aim = in_camera(camera, tool.translation() + mount.look_ahead * tool.linear().col(0));
  EXPECT_NEAR(aim.x() / aim.z(), 0.0, 1e-9);
  EXPECT_NEAR(aim.y() / aim.z(), 0.0, 1e-9);
  const Vec3d centre = in_camera(camera, tool.translation());
  ASSERT_GT(centre.z(), 0.0);
  const double u = camera.fx * centre.x() / centre.z() + camera.cx, v = camera.fy * centre.y() / centre.z() + camera.cy;
  EXPECT_GT(u, 0.0);
  EXPECT_LT(u, 128.0);
  EXPECT_GT(v, 0.0);
  EXPECT_LT(v, 96.0);
  EXPECT_DOUBLE_EQ(camera.fx, 64.0);  // a 90-degree lens: half the width
}

}  // namespace
}  // namespace gambench::sim
