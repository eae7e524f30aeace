// Expert demonstrations of one task: the expert runs from consecutive seeds until the
// wanted number succeed, failed ones discarded and counted. What `gambench collect`
// writes to a demo file, and what the pipeline's demo sets are.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <gambench/dataset.hpp>

#include "files/demo_file.hpp"
#include "plugin_loading/plugin_registry.hpp"
#include "process/progress_line.hpp"

namespace gambench::host {

struct DemoCollectionRequest {
  std::string task;
  int episodes = 50;  // demonstrations to train on
  int held_out = 0;   // further ones, marked held out
  std::uint64_t seed = 0;  // of the first attempt; attempt i uses seed + i
  int image_size = 0;      // square frames to record (0: state only)
  std::vector<std::string> overrides;  // task config key=value
};

struct DemoCollection {
  Dataset dataset;        // episodes + held_out demos, the held-out ones last
  DemoFileInfo file_info;  // task, instruction, control rates, provenance
  int attempts = 0;
  int discarded = 0;
  std::size_t steps() const;
};

// Throws std::runtime_error naming the task when an episode ends in a plugin error, or
// when fewer than the wanted demos succeed in 3 x as many attempts (an expert that fails
// that often has a bug, and its data would not be trustworthy).
DemoCollection collect_demonstrations(const PluginRegistry& plugins, const DemoCollectionRequest& request,
                                      ProgressLine& progress);

}  // namespace gambench::host
