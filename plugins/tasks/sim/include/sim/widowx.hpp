// The WidowX 250 of assets/robots/widowx250: its controller settings and home pose.
#pragma once

#include <filesystem>
#include <string>

#include "sim/arm_controller.hpp"

namespace gambench::sim {

// An asset under assets/: GAMBENCH_ASSET_PATH folders first, then the installed
// share/gambench/assets beside the plugin library, else the build tree's source tree.
std::filesystem::path asset_path(const std::string& relative);

ArmSpec widowx_arm_spec();
// Joint positions with the gripper 15 cm above the table, pointing down.
VectorXd widowx_home_pose();

}  // namespace gambench::sim
