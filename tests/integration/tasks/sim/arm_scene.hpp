// A table, the WidowX at the origin of its top, and optionally a block: the scene the
// controller tests run in.
#pragma once

#include <memory>

#include "sim/arm_controller.hpp"
#include "sim/widowx.hpp"

namespace gambench::sim::test {

struct ArmScene {
  explicit ArmScene(bool with_block, const Vec3d& block_position = Vec3d(0.3, 0.0, 0.015)) {
    world = std::make_unique<World>();
    world->add_object("table", load_urdf(asset_path("scene/table.urdf")), Transform::Identity(), {}, true);
    auto& arm = world->add_articulated("robot", load_urdf(asset_path("robots/widowx250/widowx250.urdf")),
                                       Transform::Identity(), true);
    controller = std::make_unique<ArmController>(*world, arm, widowx_arm_spec());
    controller->reset(widowx_home_pose(), 1.0);
    if (with_block) {
      SurfaceMaterial wood;
      wood.friction = 0.8;
      world->add_object("block", load_urdf(asset_path("objects/green_block.urdf")),
                        make_transform(block_position, Mat3d::Identity()), wood);
    }
  }
  // A downward-pointing gripper (tool x axis along -z), yawed by `yaw` about z.
  static Mat3d top_down(double yaw) {
    return Eigen::AngleAxisd(yaw, Vec3d::UnitZ()).toRotationMatrix() *
           Eigen::AngleAxisd(M_PI / 2, Vec3d::UnitY()).toRotationMatrix();
  }
  ControlReport move(const Vec3d& position, const Mat3d& rotation, double gripper, int periods = 1) {
    ControlReport report;
    for (int i = 0; i < periods; ++i) report = controller->apply(position, rotation_vector(rotation), gripper, 100);
    return report;
  }
  std::unique_ptr<World> world;
  std::unique_ptr<ArmController> controller;
};

}  // namespace gambench::sim::test
