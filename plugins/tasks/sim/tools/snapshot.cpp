// sim-snapshot: renders the WidowX 250 over the table with a block in front of it and
// writes a PNG, so a person can see what the simulation looks like.
//   sim-snapshot --out arm.png [--width 640 --height 480]
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "sim/renderer.hpp"
#include "sim/widowx.hpp"

int main(int argc, char** argv) {
  using namespace gambench::sim;
  std::string out = "arm.png";
  int width = 640, height = 480;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--out")) out = argv[i + 1];
    else if (!std::strcmp(argv[i], "--width")) width = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--height")) height = std::atoi(argv[i + 1]);
    else {
      std::cerr << "usage: sim-snapshot [--out F.png] [--width W] [--height H]\n";
      return 2;
    }
  }
  try {
    World world;
    world.add_object("table", load_urdf(asset_path("scene/table.urdf")), Transform::Identity(), {}, true);
    auto& arm = world.add_articulated("robot", load_urdf(asset_path("robots/widowx250/widowx250.urdf")),
                                      Transform::Identity(), true);
    ArmController controller(world, arm, widowx_arm_spec());
    controller.reset(widowx_home_pose(), 1.0);
    world.add_object("block", load_urdf(asset_path("objects/green_block.urdf")),
                     make_transform(Vec3d(0.3, 0.05, 0.015), Mat3d::Identity()));
    for (int i = 0; i < 50; ++i) world.step();
    std::string error;
    auto renderer = Renderer::create(error);
    if (!renderer) {
      std::cerr << "sim-snapshot: " << error << "\n";
      return 1;
    }
    Camera camera;
    camera.pose = Camera::look_at(Vec3d(0.95, -0.65, 0.6), Vec3d(0.15, 0.0, 0.12));
    camera = camera.resized(width, height);
    write_png(out, renderer->render(draw_items(world), camera, Lighting{}));
    std::cout << "wrote " << out << " (" << width << "x" << height << ", " << renderer->description() << ")\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "sim-snapshot: " << e.what() << "\n";
    return 1;
  }
}
