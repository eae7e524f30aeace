// gambench check TASK.toml: a task file read by the loaded family that reads its kind,
// with every problem located, and what it defines (objects, goal, grid) for printing.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "plugin_loading/plugin_registry.hpp"

namespace gambench::host {

// A TOML file with a [task] table and no [experiment] table.
bool looks_like_task_file(const std::filesystem::path& file);

struct TaskFileReport {
  std::string family;  // the plugin that read it
  TaskInfo info;
  std::vector<EpisodeSpec> grid;
  const PluginRecord* registered = nullptr;  // the registered task of the same name, if any
};

// Throws ConfigErrors, one diagnostic per problem of the file (file:line:column).
TaskFileReport check_task_file(const PluginRegistry& registry, const std::filesystem::path& file);

}  // namespace gambench::host
