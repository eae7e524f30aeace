#include "sim/widowx.hpp"

#include <cstdlib>
#include <dlfcn.h>
#include <sstream>
#include <stdexcept>

namespace gambench::sim {

namespace {

std::vector<std::filesystem::path> asset_roots() {
  std::vector<std::filesystem::path> roots;
  if (const char* env = std::getenv("GAMBENCH_ASSET_PATH")) {
    std::stringstream stream(env);
    std::string item;
    while (std::getline(stream, item, ':')) {
      if (!item.empty()) roots.emplace_back(item);
    }
  }
  // Installed: the assets sit at a fixed place relative to the plugin library that
  // holds this code, wherever the prefix was moved.
  Dl_info library{};
  if (::dladdr(reinterpret_cast<const void*>(&asset_roots), &library) != 0 && library.dli_fname != nullptr) {
    roots.push_back((std::filesystem::path(library.dli_fname).parent_path() / GAMBENCH_INSTALLED_ASSET_DIR)
                        .lexically_normal());
  }
  roots.emplace_back(GAMBENCH_SOURCE_ASSET_DIR);  // the build tree
  return roots;
}

}  // namespace

std::filesystem::path asset_path(const std::string& relative) {
  const auto roots = asset_roots();
  for (const auto& root : roots) {
    if (std::filesystem::exists(root / relative)) return root / relative;
  }
  std::string tried;
  for (const auto& root : roots) tried += (tried.empty() ? "" : ", ") + root.string();
  throw std::runtime_error("asset '" + relative + "' not found under " + tried +
                           " (set GAMBENCH_ASSET_PATH to the folder holding gambench's assets)");
}

ArmSpec widowx_arm_spec() {
  ArmSpec spec;
  spec.arm_joints = {"waist", "shoulder", "elbow", "forearm_roll", "wrist_angle", "wrist_rotate"};
  spec.tool_link = "ee_gripper_link";
  spec.left_finger_joint = "left_finger";
  spec.right_finger_joint = "right_finger";
  spec.left_finger_link = "left_finger_link";
  spec.right_finger_link = "right_finger_link";
  return spec;
}

VectorXd widowx_home_pose() {
  VectorXd q(6);
  q << 0.0, -0.35, 0.55, 0.0, 1.37, 0.0;
  return q;
}

}  // namespace gambench::sim
