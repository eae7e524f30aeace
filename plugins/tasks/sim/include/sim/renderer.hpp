// Off-screen OpenGL 3.3 core rendering through EGL surfaceless (Mesa llvmpipe on a
// CPU machine): every URDF visual with its colour and Lambert lighting, from a pinhole
// camera, read back as RGB. libEGL is opened at run time, so a machine without it gets
// one clear error from create() and the simulation still runs without frames.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "sim/world.hpp"

namespace gambench::sim {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, top row first
};

// A pinhole camera, OpenCV convention: +z forward, +x right, +y down in the camera frame.
struct Camera {
  Transform pose = Transform::Identity();  // camera frame in the world
  int width = 640, height = 480;
  double fx = 623.6, fy = 623.6, cx = 320.0, cy = 240.0;
  double near_plane = 0.01, far_plane = 5.0;

  // Looking from eye at target with the given world up direction.
  static Transform look_at(const Vec3d& eye, const Vec3d& target, const Vec3d& up = Vec3d::UnitZ());
  // The same camera at another resolution, intrinsics scaled with it.
  Camera resized(int new_width, int new_height) const;
};

struct Lighting {
  Vec3d direction{0.3, 0.2, 1.0};  // towards the light, world frame
  double intensity = 0.75;
  double ambient = 0.35;
  Vec3d background{0.55, 0.6, 0.68};
};

struct DrawItem {
  const Geometry* geometry = nullptr;
  Transform pose = Transform::Identity();  // geometry frame in the world
  Vec4d rgba{0.7, 0.7, 0.7, 1.0};
  // A procedural texture: a checkerboard in world x-y with cells of this size (metres;
  // 0 for none) alternating rgba and checker_rgba (the visual shift's table texture).
  double checker_size = 0.0;
  Vec4d checker_rgba{0.0, 0.0, 0.0, 1.0};
};

// Every visual of every body in the world, at its current pose.
std::vector<DrawItem> draw_items(const World& world);

class Renderer {
 public:
  virtual ~Renderer() = default;
  // A renderer, or nullptr with `error` saying what is missing (library, display, GL version).
  static std::unique_ptr<Renderer> create(std::string& error);
  virtual RgbImage render(const std::vector<DrawItem>& items, const Camera& camera, const Lighting& lighting) = 0;
  virtual std::string description() const = 0;  // GL vendor, renderer, version
};

}  // namespace gambench::sim
