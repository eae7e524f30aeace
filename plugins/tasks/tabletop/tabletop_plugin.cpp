// tabletop: every task file (*.toml) becomes a WidowX tabletop task.
#include <gambench/plugin.hpp>

#include "sim/data_folder.hpp"

#include "tabletop/tabletop_task.hpp"
#include "tabletop/task_file.hpp"

namespace {

class TabletopFamily final : public gambench::TaskFamily {
 public:
  std::string file_extension() const override { return ".toml"; }

  // Installed: the task files sit at a fixed place relative to this library; in the
  // build tree, the source tree's plugins/tasks (one folder per suite).
  std::vector<std::string> builtin_folders() const override {
    const auto folder = gambench::sim::data_folder(GAMBENCH_INSTALLED_TASK_DIR, "plugins/tasks");
    if (!folder) return {};
    return {folder->string()};
  }

  std::unique_ptr<gambench::Task> create(const std::string& path) const override {
    return std::make_unique<gambench::tabletop::TabletopTask>(gambench::tabletop::read_task_file(path));
  }
};

}  // namespace

GAMBENCH_REGISTER_TASK_FAMILY(TabletopFamily, "tabletop", "WidowX tabletop tasks from task files (*.toml)")
