// Where the task plugins' data (assets, task files) lives. No path is compiled in: a
// plugin's bytes key its cells, so they must not depend on the folder it was built in.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace gambench::sim {

// The name of the link the build puts in its binary folder, to the source tree.
inline constexpr const char* kSourceTreeLink = "gambench-source";

// The folder of the binary (plugin library or executable) that holds this code.
std::filesystem::path binary_folder();

// Installed: `installed_relative` from the binary's folder. Build tree: `in_source_tree`
// under the kSourceTreeLink link in the binary's folder or the nearest parent that has
// one. Nothing when neither is a folder.
std::optional<std::filesystem::path> data_folder(const std::filesystem::path& installed_relative,
                                                 const std::filesystem::path& in_source_tree);
// The same search from `start` instead of the binary's folder.
std::optional<std::filesystem::path> data_folder_from(const std::filesystem::path& start,
                                                      const std::filesystem::path& installed_relative,
                                                      const std::filesystem::path& in_source_tree);

}  // namespace gambench::sim
