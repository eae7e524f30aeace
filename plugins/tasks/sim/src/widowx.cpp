#include "sim/widowx.hpp"

#include "sim/data_folder.hpp"

#include <cstdlib>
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
  if (auto folder = data_folder(GAMBENCH_INSTALLED_ASSET_DIR, "assets")) roots.push_back(std::move(*folder));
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
  if (tried.empty()) tried = "no folder (no installed share/gambench/assets, no build tree)";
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
