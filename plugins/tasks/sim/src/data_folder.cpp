#include "sim/data_folder.hpp"

#include <dlfcn.h>

namespace gambench::sim {

namespace {
// Internal linkage: its address cannot be interposed by another binary's copy of this code.
void address_in_this_binary() {}
}  // namespace

std::filesystem::path binary_folder() {
  Dl_info binary{};
  if (::dladdr(reinterpret_cast<const void*>(&address_in_this_binary), &binary) == 0 || binary.dli_fname == nullptr) return {};
  std::error_code error;
  const auto absolute = std::filesystem::absolute(binary.dli_fname, error);
  return error ? std::filesystem::path{} : absolute.parent_path().lexically_normal();
}

std::optional<std::filesystem::path> data_folder(const std::filesystem::path& installed_relative,
                                                 const std::filesystem::path& in_source_tree) {
  return data_folder_from(binary_folder(), installed_relative, in_source_tree);
}

std::optional<std::filesystem::path> data_folder_from(const std::filesystem::path& start,
                                                      const std::filesystem::path& installed_relative,
                                                      const std::filesystem::path& in_source_tree) {
  if (start.empty()) return std::nullopt;
  std::error_code error;
  const auto installed = (start / installed_relative).lexically_normal();
  if (std::filesystem::is_directory(installed, error)) return installed;
  for (auto folder = start;; folder = folder.parent_path()) {
    const auto candidate = folder / kSourceTreeLink / in_source_tree;
    if (std::filesystem::is_directory(candidate, error)) return candidate;
    if (folder == folder.root_path() || folder.empty()) return std::nullopt;
  }
}

}  // namespace gambench::sim
