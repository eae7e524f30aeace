#include "config/task_file_check.hpp"

#include "config/config_loader.hpp"

namespace gambench::host {

bool looks_like_task_file(const std::filesystem::path& file) {
  if (file.extension() != ".toml") return false;
  try {
    const toml::table table = parse_toml_file(file);
    return table.contains("task") && !table.contains("experiment");
  } catch (const ConfigErrors&) {
    return false;  // the experiment reader reports the syntax error
  }
}

TaskFileReport check_task_file(const PluginRegistry& registry, const std::filesystem::path& file) {
  const PluginRecord* family = registry.family_for(file);
  if (family == nullptr) {
    throw ConfigErrors({{file.string(), "no loaded task family reads '" + file.extension().string() +
                                            "' files (is the tabletop plugin in the plugin folder?)"}});
  }
  std::unique_ptr<Task> task;
  try {
    task = family->family->create(std::filesystem::absolute(file).lexically_normal().string());
  } catch (const TaskFileError& e) {
    std::vector<ConfigDiagnostic> diagnostics;
    for (const auto& p : e.problems()) diagnostics.push_back({p.location, p.message});
    throw ConfigErrors(std::move(diagnostics));
  } catch (const std::exception& e) {
    throw ConfigErrors({{file.string(), std::string("task family '") + family->name + "': " + e.what()}});
  }
  TaskFileReport report;
  report.family = family->name;
  report.info = task->info();
  report.grid = task->episodes();
  report.registered = registry.find(PluginKind::task, report.info.name);
  return report;
}

}  // namespace gambench::host
