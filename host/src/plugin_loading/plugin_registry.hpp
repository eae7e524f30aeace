// Finds, checks and keeps plugin libraries. Loading never prints: every refused file
// becomes a LoadError with its stage, path and details, for the caller to show.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include <gambench/plugin.hpp>

namespace boost::dll {
class shared_library;
}

namespace gambench::host {

enum class LoadStage {
  not_found,
  dlopen,
  missing_symbol,
  abi_mismatch,
  fingerprint_mismatch,
  create_failed,
  duplicate_name,
  task_file,  // a task file a task family refused, with its located problems
};

const char* to_string(LoadStage stage);

struct LoadError {
  LoadStage stage;
  std::string path;     // the file, or the plugin name for not_found
  std::string details;  // dlerror text, the plugin's own message, both fingerprints...

  std::string message() const;  // "<stage>: <path>: <details>"
};

// A value or the reason there is none.
template <typename T>
class LoadResult {
 public:
  LoadResult(T value) : state_(std::move(value)) {}
  LoadResult(LoadError error) : state_(std::move(error)) {}

  bool ok() const { return std::holds_alternative<T>(state_); }
  const T& value() const& { return std::get<T>(state_); }
  T&& value() && { return std::get<T>(std::move(state_)); }
  const LoadError& error() const { return std::get<LoadError>(state_); }

 private:
  std::variant<T, LoadError> state_;
};

struct PluginRecord {
  PluginKind kind = PluginKind::policy;
  std::string name;
  std::string description;
  std::string fingerprint;
  std::filesystem::path path;  // the library, or the task file of a task a family reads
  ConfigSchema schema;  // read from a probe instance at load time
  std::shared_ptr<boost::dll::shared_library> library;
  const PluginManifest* manifest = nullptr;
  // The bytes that define what it does, for content keys: the library, and a task file.
  std::vector<std::filesystem::path> key_files;
  std::shared_ptr<const TaskFamily> family;  // a task family, or the family of a file's task
  std::filesystem::path task_file;           // set for a task read from a file
  bool task_files_scanned = false;           // a family whose own task folders were read
};

// The ':'-separated folders of an environment variable (none if it is unset).
std::vector<std::filesystem::path> environment_folders(const char* variable);

// The fields of two fingerprints that differ, as "field: host=... plugin=..." lines.
std::vector<std::string> fingerprint_differences(const std::string& host, const std::string& plugin);

class PluginRegistry final {
 public:
  // The host's own build fingerprint (what plugins must match).
  static std::string host_fingerprint();

  // The build's plugin folder (<exe dir>/plugins, or <prefix>/lib/gambench/plugins
  // when installed), then GAMBENCH_PLUGIN_PATH (':'-separated), then extra_dirs.
  static std::vector<std::filesystem::path> search_path(const std::vector<std::filesystem::path>& extra_dirs);

  // Loads every *.so in each folder (sorted by name, so duplicates resolve the same way
  // every time: the first path wins). A folder that does not exist is a not_found error.
  // Then each task family's task files: its own folders, then GAMBENCH_TASK_PATH's.
  void scan(const std::vector<std::filesystem::path>& directories);
  // Task files (searched recursively) for every loaded family: --task-dir.
  void scan_task_folders(const std::vector<std::filesystem::path>& folders);
  // Loads one file.
  void load_file(const std::filesystem::path& path);

  const std::vector<PluginRecord>& plugins() const { return plugins_; }
  const std::vector<LoadError>& refused() const { return refused_; }
  const std::vector<std::filesystem::path>& searched() const { return searched_; }

  const PluginRecord* find(PluginKind kind, const std::string& name) const;
  // A not_found error listing the plugins of that kind that do exist.
  LoadError not_found(PluginKind kind, const std::string& name) const;

  // New objects; each keeps its library loaded for as long as it lives.
  LoadResult<std::shared_ptr<Policy>> create_policy(const std::string& name) const;
  LoadResult<std::shared_ptr<Task>> create_task(const std::string& name) const;
  // The loaded task family that reads files like this one (by ending), or nullptr.
  const PluginRecord* family_for(const std::filesystem::path& file) const;

 private:
  LoadResult<std::shared_ptr<void>> create_object(PluginKind kind, const std::string& name) const;
  void load_task_folder(const PluginRecord& family, const std::filesystem::path& folder);
  void load_task_file(const PluginRecord& family, const std::filesystem::path& file);

  std::vector<PluginRecord> plugins_;
  std::vector<LoadError> refused_;
  std::vector<std::filesystem::path> searched_;
};

// Creates an object through a manifest, turning a failed create into a LoadError.
LoadResult<std::shared_ptr<void>> create_from_manifest(const PluginRecord& record);

}  // namespace gambench::host
