// Demonstrations on disk in the robomimic/LIBERO HDF5 layout:
//   /data                      attrs: task, instruction, action_convention, num_demos,
//                              total, problem_info (JSON), env_args (JSON), ...
//   /data/demo_<i>/actions     N x 7 float32 (position, rotation vector, gripper)
//   /data/demo_<i>/obs/<key>   ee_pos, ee_ori, gripper_states, joint_states,
//                              object_state, agentview_rgb (N x H x W x 3 uint8)
// The reader also takes LIBERO's own files (delta actions at 20 Hz, frames stored
// upside down when macros_image_convention is "opengl").
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

#include <gambench/dataset.hpp>
#include <nlohmann/json.hpp>

namespace gambench::host {

class DemoFileError final : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DemoFileInfo {
  std::string task;
  std::string instruction;
  nlohmann::json env_args = nlohmann::json::object();   // task config, control rate, ...
  nlohmann::json metadata = nlohmann::json::object();   // commit, fingerprint, seeds, ...
};

// Written to a temporary name and renamed, so a killed collect never leaves a partial file.
void write_demo_file(const std::filesystem::path& path, const DemoFileInfo& info, const Dataset& dataset);

// Throws DemoFileError naming the file and the missing or malformed dataset. A forked
// child reads the file and hands this process a clean copy: where libhdf5 crashes on a
// corrupt file, the error names the dataset or attribute it was reading, and this
// process lives on.
Dataset read_demo_file(const std::filesystem::path& path);

std::string to_json(const EpisodeSpec& spec);
EpisodeSpec episode_spec_from_json(const std::string& text);

}  // namespace gambench::host
