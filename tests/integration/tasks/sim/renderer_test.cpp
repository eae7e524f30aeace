#include "sim/renderer.hpp"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <set>

#include "arm_scene.hpp"

namespace gambench::sim {
namespace {

// This machine and CI have Mesa's EGL: a renderer that cannot be created is a failure.
std::unique_ptr<Renderer> make_renderer() {
  std::string error;
  auto renderer = Renderer::create(error);
  if (!renderer) ADD_FAILURE() << error;
  return renderer;
}

Camera overview(int width, int height) {
  Camera camera;
  camera.pose = Camera::look_at(Vec3d(0.95, -0.65, 0.6), Vec3d(0.15, 0.0, 0.12));
  return camera.resized(width, height);
}

double fraction_differing(const RgbImage& a, const RgbImage& b) {
  std::size_t differing = 0;
  for (std::size_t i = 0; i < a.rgb.size(); i += 3) {
    if (a.rgb[i] != b.rgb[i] || a.rgb[i + 1] != b.rgb[i + 1] || a.rgb[i + 2] != b.rgb[i + 2]) ++differing;
  }
  return static_cast<double>(differing) / static_cast<double>(a.rgb.size() / 3);
}

TEST(Renderer, ArmOverTheTableIsNotABlankImage) {
  auto renderer = make_renderer();
  ASSERT_TRUE(renderer);
  test::ArmScene scene(true);
  const Lighting lighting;
  const RgbImage image = renderer->render(draw_items(*scene.world), overview(96, 96), lighting);
  ASSERT_EQ(image.rgb.size(), 96u * 96u * 3u);
  std::set<int> colours;
  std::size_t background = 0;
  const auto bg = (lighting.background * 255.0).array().round().cast<int>();
  for (std::size_t i = 0; i < image.rgb.size(); i += 3) {
    colours.insert(image.rgb[i] << 16 | image.rgb[i + 1] << 8 | image.rgb[i + 2]);
    if (std::abs(image.rgb[i] - bg[0]) <= 1 && std::abs(image.rgb[i + 1] - bg[1]) <= 1 &&
        std::abs(image.rgb[i + 2] - bg[2]) <= 1) {
      ++background;
    }
  }
  EXPECT_GT(colours.size(), 8u);  // table, arm links, block, shading
  EXPECT_LT(static_cast<double>(background) / (96 * 96), 0.8);
}

TEST(Renderer, ImageChangesWhenTheCameraMoves) {
  auto renderer = make_renderer();
  ASSERT_TRUE(renderer);
  test::ArmScene scene(true);
  const auto items = draw_items(*scene.world);
  Camera moved = overview(96, 96);
  moved.pose = Camera::look_at(Vec3d(0.2, 0.9, 0.5), Vec3d(0.15, 0.0, 0.12));
  const RgbImage a = renderer->render(items, overview(96, 96), Lighting{});
  const RgbImage b = renderer->render(items, moved, Lighting{});
  const RgbImage a_again = renderer->render(items, overview(96, 96), Lighting{});
  EXPECT_GT(fraction_differing(a, b), 0.2);
  EXPECT_EQ(fraction_differing(a, a_again), 0.0);  // rendering is deterministic
}

TEST(Renderer, APointOnTheOpticalAxisLandsOnThePrincipalPoint) {
  auto renderer = make_renderer();
  ASSERT_TRUE(renderer);
  // A red sphere 1 m ahead of a camera with an off-centre principal point.
  Geometry sphere;
  sphere.type = GeometryType::sphere;
  sphere.size = Vec3d(0.02, 0.02, 0.02);
  Camera camera;
  camera.width = 64;
  camera.height = 48;
  camera.fx = camera.fy = 60;
  camera.cx = 20;
  camera.cy = 30;
  camera.pose = Camera::look_at(Vec3d(0, 0, 1), Vec3d(1, 0, 1));
  Lighting lighting;
  lighting.background = Vec3d(0, 0, 0);
  lighting.ambient = 1.0;
  lighting.intensity = 0.0;
  const RgbImage image =
      renderer->render({{&sphere, make_transform(Vec3d(1, 0, 1), Mat3d::Identity()), Vec4d(1, 0, 0, 1)}}, camera, lighting);
  auto red_at = [&](int x, int y) { return image.rgb[static_cast<std::size_t>((y * camera.width + x) * 3)] > 200; };
  EXPECT_TRUE(red_at(20, 30));
  EXPECT_FALSE(red_at(32, 24));  // the image centre is not the principal point here
  // A point 0.1 m to the camera's right (world -y when looking along +x) is fx * 0.1 px right.
  const RgbImage right = renderer->render(
      {{&sphere, make_transform(Vec3d(1, -0.1, 1), Mat3d::Identity()), Vec4d(1, 0, 0, 1)}}, camera, lighting);
  EXPECT_GT(right.rgb[static_cast<std::size_t>((30 * camera.width + 26) * 3)], 200);
}

TEST(Camera, ResizingScalesTheIntrinsics) {
  Camera camera;
  const Camera small = camera.resized(96, 72);
  EXPECT_DOUBLE_EQ(small.fx, 623.6 * 96 / 640);
  EXPECT_DOUBLE_EQ(small.cy, 240.0 * 72 / 480);
}

}  // namespace
}  // namespace gambench::sim
