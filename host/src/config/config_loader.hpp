// Strict, typed configuration from TOML and --set overrides, checked against a
// ConfigSchema. Every problem is reported with file:line:column (or the --set
// argument) and all problems of one input are reported together.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <gambench/config.hpp>
#include <toml++/toml.h>

namespace gambench::host {

struct ConfigDiagnostic {
  std::string location;  // "file.toml:12:5" or "--set model.width=abc"
  std::string message;

  std::string text() const { return location + ": " + message; }
};

// One or more configuration problems; what() has one line per problem.
class ConfigErrors final : public std::runtime_error {
 public:
  explicit ConfigErrors(std::vector<ConfigDiagnostic> diagnostics);
  const std::vector<ConfigDiagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<ConfigDiagnostic> diagnostics_;
};

// "file:line:column" of a node (toml++ keeps the source region of every node).
std::string location_of(const toml::node& node);
std::string location_of(const toml::source_region& region);

// Parses a TOML file; a missing file or a syntax error throws ConfigErrors.
toml::table parse_toml_file(const std::filesystem::path& path);
toml::table parse_toml_text(std::string_view text, const std::string& source_name);

// Validates a table against a schema: unknown keys (with the nearest known key
// suggested), wrong types, out-of-range values and bad choices go to diagnostics;
// keys not in the table take their defaults, and a missing required key is reported
// at table_location unless `supplied` (keys that overrides will set) has it. `subject`
// names what the table configures, for messages. Keys in `ignored` are left to the
// caller (a sub-table it validates against another schema).
Config validate_table(const toml::table& table, const ConfigSchema& schema, const std::string& table_location,
                      const std::string& subject, std::vector<ConfigDiagnostic>& diagnostics,
                      const std::set<std::string>& supplied = {}, const std::set<std::string>& ignored = {});

// Applies one "key=value" assignment with the same checks; the value is TOML
// (64, 0.5, true, [1, 2], "text"), and a bare word is taken as a string.
void apply_override(Config& config, const ConfigSchema& schema, const std::string& assignment,
                    const std::string& subject, std::vector<ConfigDiagnostic>& diagnostics);

// The schema's defaults; fails (into diagnostics) for required keys not in `supplied`.
Config defaults_of(const ConfigSchema& schema, const std::string& location, const std::string& subject,
                   std::vector<ConfigDiagnostic>& diagnostics, const std::set<std::string>& supplied = {});

// A plugin's whole config: the TOML file's table checked against the schema (or the
// schema's defaults when `file` is empty), then each "key=value" override. Every
// problem throws together as ConfigErrors; `location` stands for the defaults.
Config build_config(const ConfigSchema& schema, const std::filesystem::path& file,
                    const std::vector<std::string>& overrides, const std::string& location,
                    const std::string& subject);

// A plugin's ConfigError (a rule spanning keys) located where the key was written, or
// at `fallback` when the key still holds its default.
ConfigErrors located(const ConfigError& error, const Config& config, const std::string& fallback,
                     const std::string& subject);

// Throws ConfigErrors if diagnostics is not empty.
void throw_if_any(std::vector<ConfigDiagnostic> diagnostics);

}  // namespace gambench::host
