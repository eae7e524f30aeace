// gambench plugins: what was found, and why anything was refused.
#include <algorithm>
#include <memory>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "cli/text_columns.hpp"

namespace gambench::cli {
namespace {

int print_plugins(const GlobalOptions& options, bool as_json) {
  const host::PluginRegistry registry = load_plugins(options);
  if (as_json) {
    nlohmann::json out = {{"host_fingerprint", host::PluginRegistry::host_fingerprint()},
                          {"searched", nlohmann::json::array()},
                          {"plugins", nlohmann::json::array()},
                          {"refused", nlohmann::json::array()}};
    for (const auto& dir : registry.searched()) out["searched"].push_back(dir.string());
    for (const auto& p : registry.plugins()) {
      out["plugins"].push_back({{"kind", to_string(p.kind)}, {"name", p.name}, {"description", p.description},
                                {"path", p.path.string()}, {"fingerprint", p.fingerprint}});
    }
    for (const auto& e : registry.refused()) {
      out["refused"].push_back({{"stage", host::to_string(e.stage)}, {"path", e.path}, {"reason", e.details}});
    }
    std::cout << out.dump(2) << "\n";
    return kExitOk;
  }

  std::cout << "Searched:";
  for (const auto& dir : registry.searched()) std::cout << " " << dir.string();
  std::cout << "\nHost fingerprint: " << host::PluginRegistry::host_fingerprint() << "\n\n";

  std::cout << "Loaded (" << registry.plugins().size() << ")\n";
  TextColumns loaded({"KIND", "NAME", "DESCRIPTION", "PATH"});
  auto plugins = registry.plugins();
  std::sort(plugins.begin(), plugins.end(), [](const auto& a, const auto& b) {
    return std::tie(a.kind, a.name) < std::tie(b.kind, b.name);
  });
  for (const auto& p : plugins) loaded.add({to_string(p.kind), p.name, p.description, p.path.string()});
  std::cout << loaded.render();

  if (!registry.refused().empty()) {
    std::cout << "\nRefused (" << registry.refused().size() << ")\n";
    TextColumns refused({"STAGE", "PATH", "REASON"});
    for (const auto& e : registry.refused()) refused.add({host::to_string(e.stage), e.path, e.details});
    std::cout << refused.render();
  }
  return kExitOk;
}

}  // namespace

void add_plugins_command(CLI::App& app, const GlobalOptions& options, Runner& run) {
  auto* command = app.add_subcommand("plugins", "list loaded plugins and the files that were refused, with reasons");
  auto as_json = std::make_shared<bool>(false);
  command->add_flag("--json", *as_json, "print machine-readable JSON");
  command->callback([&options, &run, as_json] { run = [&options, as_json] { return print_plugins(options, *as_json); }; });
}

}  // namespace gambench::cli
