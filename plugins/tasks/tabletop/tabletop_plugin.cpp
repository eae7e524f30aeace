// tabletop: every task file (*.toml) becomes a WidowX tabletop task.
#include <dlfcn.h>
#include <gambench/plugin.hpp>

#include "tabletop/tabletop_task.hpp"
#include "tabletop/task_file.hpp"

namespace {

class TabletopFamily final : public gambench::TaskFamily {
 public:
  std::string file_extension() const override { return ".toml"; }

  // Installed: the task files sit at a fixed place relative to this library; in the
  // build tree, the source tree's plugins/tasks (one folder per suite).
  std::vector<std::string> builtin_folders() const override {
    Dl_info library{};
    if (::dladdr(reinterpret_cast<const void*>(&installed_marker), &library) != 0 && library.dli_fname != nullptr) {
      const auto installed =
          (std::filesystem::path(library.dli_fname).parent_path() / GAMBENCH_INSTALLED_TASK_DIR).lexically_normal();
      if (std::filesystem::is_directory(installed)) return {installed.string()};
    }
    return {GAMBENCH_SOURCE_TASK_DIR};
  }

  std::unique_ptr<gambench::Task> create(const std::string& path) const override {
    return std::make_unique<gambench::tabletop::TabletopTask>(gambench::tabletop::read_task_file(path));
  }

 private:
  static void installed_marker() {}
};

}  // namespace

GAMBENCH_REGISTER_TASK_FAMILY(TabletopFamily, "tabletop", "WidowX tabletop tasks from task files (*.toml)")
