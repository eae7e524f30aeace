#include "plugin_loading/plugin_registry.hpp"

#include <algorithm>
#include <array>
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <cstdlib>
#include <dlfcn.h>
#include <exception>
#include <map>
#include <sstream>

namespace gambench::host {
namespace fs = std::filesystem;

const char* to_string(LoadStage stage) {
  switch (stage) {
    case LoadStage::not_found: return "not_found";
    case LoadStage::dlopen: return "dlopen";
    case LoadStage::missing_symbol: return "missing_symbol";
    case LoadStage::abi_mismatch: return "abi_mismatch";
    case LoadStage::fingerprint_mismatch: return "fingerprint_mismatch";
    case LoadStage::create_failed: return "create_failed";
    case LoadStage::duplicate_name: return "duplicate_name";
    case LoadStage::task_file: return "task_file";
  }
  return "unknown";
}

std::string LoadError::message() const {
  return std::string(to_string(stage)) + ": " + path + ": " + details;
}

namespace {

std::map<std::string, std::string> parse_fingerprint(const std::string& text) {
  std::map<std::string, std::string> fields;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ';')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) {
      fields[item] = "";
    } else {
      fields[item.substr(0, eq)] = item.substr(eq + 1);
    }
  }
  return fields;
}

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += separator;
    out += items[i];
  }
  return out;
}

// A task from a family's file; the deleter holds the family, and so its library, for
// as long as the task lives.
LoadResult<std::shared_ptr<Task>> task_from_file(const std::shared_ptr<const TaskFamily>& family, const fs::path& file,
                                                 LoadStage stage) {
  try {
    std::unique_ptr<Task> task = family->create(file.string());
    return std::shared_ptr<Task>(task.release(), [family](Task* t) { delete t; });
  } catch (const std::exception& e) {
    return LoadError{stage, file.string(), e.what()};
  }
}

}  // namespace

std::vector<fs::path> environment_folders(const char* variable) {
  std::vector<fs::path> folders;
  if (const char* env = std::getenv(variable); env != nullptr) {
    std::stringstream stream(env);
    std::string item;
    while (std::getline(stream, item, ':')) {
      if (!item.empty()) folders.emplace_back(item);
    }
  }
  return folders;
}

std::vector<std::string> fingerprint_differences(const std::string& host, const std::string& plugin) {
  const auto host_fields = parse_fingerprint(host);
  const auto plugin_fields = parse_fingerprint(plugin);
  std::vector<std::string> keys;
  for (const auto& [key, value] : host_fields) keys.push_back(key);
  for (const auto& [key, value] : plugin_fields) {
    if (!host_fields.contains(key)) keys.push_back(key);
  }
  std::vector<std::string> differences;
  for (const auto& key : keys) {
    const auto h = host_fields.find(key);
    const auto p = plugin_fields.find(key);
    const std::string host_value = h == host_fields.end() ? "(absent)" : h->second;
    const std::string plugin_value = p == plugin_fields.end() ? "(absent)" : p->second;
    if (host_value != plugin_value) {
      differences.push_back(key + ": host=" + host_value + " plugin=" + plugin_value);
    }
  }
  return differences;
}

std::string PluginRegistry::host_fingerprint() { return GAMBENCH_BUILD_FINGERPRINT; }

std::vector<fs::path> PluginRegistry::search_path(const std::vector<fs::path>& extra_dirs) {
  std::vector<fs::path> dirs;
  boost::dll::fs::error_code ec;
  const fs::path exe_dir = fs::path(boost::dll::program_location(ec).parent_path().string());
  if (!ec) {
    const fs::path build_dir = exe_dir / "plugins";
    const fs::path installed_dir = exe_dir.parent_path() / "lib" / "gambench" / "plugins";
    if (fs::is_directory(build_dir)) {
      dirs.push_back(build_dir);
    } else if (fs::is_directory(installed_dir)) {
      dirs.push_back(installed_dir);
    }
  }
  for (const auto& dir : environment_folders("GAMBENCH_PLUGIN_PATH")) dirs.push_back(dir);
  for (const auto& dir : extra_dirs) dirs.push_back(dir);
  return dirs;
}

void PluginRegistry::scan(const std::vector<fs::path>& directories) {
  for (const auto& dir : directories) {
    searched_.push_back(dir);
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
      refused_.push_back({LoadStage::not_found, dir.string(), "plugin folder does not exist"});
      continue;
    }
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      if (entry.is_regular_file() && entry.path().extension() == ".so") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& file : files) load_file(file);
  }
  // Each new family's own task files, then GAMBENCH_TASK_PATH's.
  for (std::size_t i = 0; i < plugins_.size(); ++i) {
    if (plugins_[i].kind != PluginKind::task_family || plugins_[i].task_files_scanned) continue;
    plugins_[i].task_files_scanned = true;
    const std::shared_ptr<const TaskFamily> family = plugins_[i].family;
    const PluginRecord family_record = plugins_[i];
    std::vector<fs::path> folders;
    try {
      for (const auto& folder : family->builtin_folders()) folders.emplace_back(folder);
    } catch (const std::exception& e) {
      refused_.push_back({LoadStage::create_failed, family_record.path.string(), std::string("builtin_folders() threw: ") + e.what()});
    }
    for (const auto& folder : environment_folders("GAMBENCH_TASK_PATH")) folders.push_back(folder);
    for (const auto& folder : folders) load_task_folder(family_record, folder);
  }
}

void PluginRegistry::scan_task_folders(const std::vector<fs::path>& folders) {
  for (const auto& folder : folders) {
    bool any_family = false;
    for (std::size_t i = 0; i < plugins_.size(); ++i) {
      if (plugins_[i].kind != PluginKind::task_family) continue;
      any_family = true;
      const PluginRecord family_record = plugins_[i];
      load_task_folder(family_record, folder);
    }
    if (!any_family) {
      refused_.push_back({LoadStage::not_found, folder.string(), "no task family plugin (e.g. tabletop) is loaded to read it"});
    }
  }
}

void PluginRegistry::load_task_folder(const PluginRecord& family, const fs::path& folder) {
  searched_.push_back(folder);
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    refused_.push_back({LoadStage::not_found, folder.string(), "task folder does not exist"});
    return;
  }
  const std::string extension = family.family->file_extension();
  std::vector<fs::path> files;
  for (auto it = fs::recursive_directory_iterator(folder, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (it->is_regular_file() && it->path().extension() == extension) files.push_back(it->path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& file : files) load_task_file(family, file);
}

void PluginRegistry::load_task_file(const PluginRecord& family, const fs::path& file) {
  const fs::path path = fs::absolute(file).lexically_normal();
  auto created = task_from_file(family.family, path, LoadStage::task_file);
  if (!created.ok()) {
    refused_.push_back(created.error());
    return;
  }
  const std::shared_ptr<Task> probe = std::move(created).value();
  PluginRecord record = family;
  record.kind = PluginKind::task;
  record.path = path;
  record.task_file = path;
  record.key_files = {family.path, path};
  try {
    const TaskInfo info = probe->info();
    record.name = info.name;
    record.description = info.instruction;
    record.schema = probe->config_schema();
  } catch (const std::exception& e) {
    refused_.push_back({LoadStage::create_failed, path.string(), std::string("info() threw: ") + e.what()});
    return;
  }
  if (const PluginRecord* existing = find(PluginKind::task, record.name); existing != nullptr) {
    refused_.push_back({LoadStage::duplicate_name, path.string(),
                        "task '" + record.name + "' is already provided by " + existing->path.string()});
    return;
  }
  plugins_.push_back(std::move(record));
}

const PluginRecord* PluginRegistry::family_for(const fs::path& file) const {
  for (const auto& record : plugins_) {
    if (record.kind == PluginKind::task_family && file.extension() == record.family->file_extension()) return &record;
  }
  return nullptr;
}

void PluginRegistry::load_file(const fs::path& path) {
  const std::string path_text = path.string();
  auto library = std::make_shared<boost::dll::shared_library>();
  try {
    // RTLD_NOW: an unresolved symbol is a load error now, not a crash mid-rollout.
    // RTLD_NODELETE: never unmapped, because libtorch's thread pools outlive dlclose.
    const auto mode = static_cast<boost::dll::load_mode::type>(RTLD_NOW | RTLD_NODELETE);
    library->load(boost::dll::fs::path(path_text), mode);
  } catch (const std::exception& e) {
    refused_.push_back({LoadStage::dlopen, path_text, e.what()});
    return;
  }
  if (!library->has(kManifestSymbol)) {
    refused_.push_back({LoadStage::missing_symbol, path_text,
                        std::string("no '") + kManifestSymbol +
                            "' symbol: not a gambench plugin (register it with GAMBENCH_REGISTER_POLICY "
                            "or GAMBENCH_REGISTER_TASK)"});
    return;
  }
  const auto& manifest = library->get_alias<const PluginManifest>(kManifestSymbol);
  if (manifest.abi_version != kAbiVersion) {
    refused_.push_back({LoadStage::abi_mismatch, path_text,
                        "plugin ABI version " + std::to_string(manifest.abi_version) +
                            ", host supports " + std::to_string(kAbiVersion) + "; rebuild it against this SDK"});
    return;
  }
  if (manifest.struct_size != sizeof(PluginManifest)) {
    refused_.push_back({LoadStage::abi_mismatch, path_text,
                        "manifest is " + std::to_string(manifest.struct_size) + " bytes, host expects " +
                            std::to_string(sizeof(PluginManifest)) + "; rebuild it against this SDK"});
    return;
  }
  if (manifest.kind != PluginKind::policy && manifest.kind != PluginKind::task &&
      manifest.kind != PluginKind::task_family) {
    refused_.push_back({LoadStage::abi_mismatch, path_text,
                        "unknown plugin kind " + std::to_string(static_cast<std::uint32_t>(manifest.kind))});
    return;
  }
  const std::string name = manifest.name != nullptr ? manifest.name : "";
  const std::string fingerprint = manifest.build_fingerprint != nullptr ? manifest.build_fingerprint : "";
  const std::string host = host_fingerprint();
  if (fingerprint != host) {
    refused_.push_back({LoadStage::fingerprint_mismatch, path_text,
                        "plugin '" + name + "' was built differently from this host (" +
                            join(fingerprint_differences(host, fingerprint), "; ") + ")\n  host:   " + host +
                            "\n  plugin: " + fingerprint});
    return;
  }
  if (name.empty() || manifest.create == nullptr || manifest.destroy == nullptr) {
    refused_.push_back({LoadStage::abi_mismatch, path_text, "manifest has no name or no create/destroy function"});
    return;
  }
  if (const PluginRecord* existing = find(manifest.kind, name); existing != nullptr) {
    refused_.push_back({LoadStage::duplicate_name, path_text,
                        std::string(to_string(manifest.kind)) + " '" + name + "' is already provided by " +
                            existing->path.string()});
    return;
  }

  PluginRecord record;
  record.kind = manifest.kind;
  record.name = name;
  record.description = manifest.description != nullptr ? manifest.description : "";
  record.fingerprint = fingerprint;
  record.path = path;
  record.library = library;
  record.manifest = &manifest;
  record.key_files = {path};
  // A probe instance proves create() works and yields the config schema.
  auto probe = create_from_manifest(record);
  if (!probe.ok()) {
    refused_.push_back(probe.error());
    return;
  }
  if (record.kind == PluginKind::task_family) {
    record.family = std::static_pointer_cast<const TaskFamily>(std::move(probe).value());
    plugins_.push_back(std::move(record));
    return;
  }
  try {
    if (record.kind == PluginKind::policy) {
      record.schema = static_cast<Policy*>(probe.value().get())->config_schema();
    } else {
      record.schema = static_cast<Task*>(probe.value().get())->config_schema();
    }
  } catch (const std::exception& e) {
    refused_.push_back({LoadStage::create_failed, path_text, std::string("config_schema() threw: ") + e.what()});
    return;
  }
  plugins_.push_back(std::move(record));
}

const PluginRecord* PluginRegistry::find(PluginKind kind, const std::string& name) const {
  for (const auto& record : plugins_) {
    if (record.kind == kind && record.name == name) return &record;
  }
  return nullptr;
}

LoadError PluginRegistry::not_found(PluginKind kind, const std::string& name) const {
  std::vector<std::string> known;
  for (const auto& record : plugins_) {
    if (record.kind == kind) known.push_back(record.name);
  }
  std::string details = std::string("no ") + to_string(kind) + " plugin named '" + name + "'; ";
  details += known.empty() ? std::string("none was loaded") : "loaded: " + join(known, ", ");
  for (const auto& error : refused_) {
    details += "\n  refused " + error.message();
  }
  return {LoadStage::not_found, name, details};
}

LoadResult<std::shared_ptr<void>> create_from_manifest(const PluginRecord& record) {
  std::array<char, 1024> error{};
  void* object = record.manifest->create(error.data(), error.size());
  if (object == nullptr) {
    return LoadError{LoadStage::create_failed, record.path.string(),
                     std::string(to_string(record.kind)) + " '" + record.name + "' create() failed: " + error.data()};
  }
  // The deleter holds the library, so it stays mapped while any object lives.
  auto destroy = record.manifest->destroy;
  auto library = record.library;
  return std::shared_ptr<void>(object, [destroy, library](void* p) { destroy(p); });
}

LoadResult<std::shared_ptr<void>> PluginRegistry::create_object(PluginKind kind, const std::string& name) const {
  const PluginRecord* record = find(kind, name);
  if (record == nullptr) return not_found(kind, name);
  return create_from_manifest(*record);
}



LoadResult<std::shared_ptr<Policy>> PluginRegistry::create_policy(const std::string& name) const {
  auto object = create_object(PluginKind::policy, name);
  if (!object.ok()) return object.error();
  return std::static_pointer_cast<Policy>(std::move(object).value());
}

LoadResult<std::shared_ptr<Task>> PluginRegistry::create_task(const std::string& name) const {
  if (const PluginRecord* record = find(PluginKind::task, name); record != nullptr && record->family) {
    return task_from_file(record->family, record->task_file, LoadStage::create_failed);
  }
  auto object = create_object(PluginKind::task, name);
  if (!object.ok()) return object.error();
  return std::static_pointer_cast<Task>(std::move(object).value());
}

}  // namespace gambench::host
