// The gambench-saf tool built beside the gambench executable: SAF lives in the libtorch
// policy core, so the host runs the tool rather than linking libtorch.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace gambench::host {

using Waypoint7 = std::array<double, 7>;  // x, y, z, rx, ry, rz, gripper

// Throws std::runtime_error when the tool is not beside the executable.
std::filesystem::path saf_tool_path();

// The canonical shape of every chunk (each `chunk_length` consecutive waypoints of
// `waypoints`), by the policy core's SAF with basis `axes`, in the same order. Throws
// std::runtime_error with the tool's message when it fails.
std::vector<Waypoint7> canonical_shapes(const std::vector<Waypoint7>& waypoints, std::size_t chunk_length,
                                        const std::string& axes, const std::filesystem::path& scratch_dir);

}  // namespace gambench::host
