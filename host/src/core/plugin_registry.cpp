#include "core/plugin_registry.hpp"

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

}  // namespace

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
  if (const char* env = std::getenv("GAMBENCH_PLUGIN_PATH"); env != nullptr) {
    std::stringstream stream(env);
    std::string item;
    while (std::getline(stream, item, ':')) {
      if (!item.empty()) dirs.emplace_back(item);
    }
  }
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
  if (manifest.kind != PluginKind::policy && manifest.kind != PluginKind::task) {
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

  PluginRecord record{manifest.kind, name, manifest.description != nullptr ? manifest.description : "",
                      fingerprint, path, {}, library, &manifest};
  // A probe instance proves create() works and yields the config schema.
  auto probe = create_from_manifest(record);
  if (!probe.ok()) {
    refused_.push_back(probe.error());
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
  auto object = create_object(PluginKind::task, name);
  if (!object.ok()) return object.error();
  return std::static_pointer_cast<Task>(std::move(object).value());
}

}  // namespace gambench::host
