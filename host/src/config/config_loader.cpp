#include "config/config_loader.hpp"

#include <cmath>
#include <optional>
#include <set>
#include <sstream>

#include "config/suggest.hpp"

namespace gambench::host {
namespace {

std::string join_lines(const std::vector<ConfigDiagnostic>& diagnostics) {
  std::string out;
  for (std::size_t i = 0; i < diagnostics.size(); ++i) {
    if (i > 0) out += '\n';
    out += diagnostics[i].text();
  }
  return out;
}

std::string describe(const toml::node& node) {
  std::ostringstream out;
  switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: out << "the string \"" << *node.value<std::string>() << "\""; break;
    case toml::node_type::integer: out << "the integer " << *node.value<std::int64_t>(); break;
    case toml::node_type::floating_point: out << "the number " << *node.value<double>(); break;
    case toml::node_type::boolean: out << (*node.value<bool>() ? "true" : "false"); break;
    default: out << "a " << node.type(); break;
  }
  return out.str();
}

std::string format_number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// A range or choice violation of one scalar, or nullopt.
std::optional<std::string> check_bounds(const ConfigKeySpec& spec, double value) {
  if (!std::isfinite(value)) return std::string("must be finite");
  if (spec.minimum && value < *spec.minimum) return "must be >= " + format_number(*spec.minimum);
  if (spec.maximum && value > *spec.maximum) return "must be <= " + format_number(*spec.maximum);
  return std::nullopt;
}

std::optional<std::string> check_choice(const ConfigKeySpec& spec, const std::string& value) {
  if (spec.choices.empty()) return std::nullopt;
  for (const auto& choice : spec.choices) {
    if (choice == value) return std::nullopt;
  }
  std::string message = "must be one of";
  for (std::size_t i = 0; i < spec.choices.size(); ++i) message += (i ? ", \"" : " \"") + spec.choices[i] + "\"";
  if (auto guess = nearest(value, spec.choices)) message += " (did you mean \"" + *guess + "\"?)";
  return message;
}

struct Converted {
  std::optional<ConfigValue> value;
  std::string error;
};

Converted scalar_error(const ConfigKeySpec& spec, const toml::node& node) {
  return {std::nullopt, "must be " + std::string(to_string(spec.kind)) + ", got " + describe(node)};
}

std::optional<double> as_number(const toml::node& node) {
  if (node.is_integer()) return static_cast<double>(*node.value<std::int64_t>());
  if (node.is_floating_point()) return *node.value<double>();
  return std::nullopt;
}

Converted convert(const ConfigKeySpec& spec, const toml::node& node) {
  switch (spec.kind) {
    case ValueKind::boolean:
      if (!node.is_boolean()) return scalar_error(spec, node);
      return {ConfigValue{*node.value<bool>()}, {}};
    case ValueKind::integer: {
      if (!node.is_integer()) return scalar_error(spec, node);
      const auto value = *node.value<std::int64_t>();
      if (auto bad = check_bounds(spec, static_cast<double>(value))) return {std::nullopt, *bad};
      return {ConfigValue{value}, {}};
    }
    case ValueKind::real: {
      const auto value = as_number(node);
      if (!value) return scalar_error(spec, node);
      if (auto bad = check_bounds(spec, *value)) return {std::nullopt, *bad};
      return {ConfigValue{*value}, {}};
    }
    case ValueKind::string: {
      if (!node.is_string()) return scalar_error(spec, node);
      auto value = *node.value<std::string>();
      if (auto bad = check_choice(spec, value)) return {std::nullopt, *bad};
      return {ConfigValue{std::move(value)}, {}};
    }
    case ValueKind::integer_list:
    case ValueKind::real_list:
    case ValueKind::string_list: {
      const toml::array* array = node.as_array();
      if (array == nullptr) return scalar_error(spec, node);
      std::vector<std::int64_t> integers;
      std::vector<double> reals;
      std::vector<std::string> strings;
      for (std::size_t i = 0; i < array->size(); ++i) {
        const toml::node& element = *array->get(i);
        const std::string where = "element " + std::to_string(i) + " ";
        if (spec.kind == ValueKind::integer_list) {
          if (!element.is_integer()) return {std::nullopt, where + "must be an integer, got " + describe(element)};
          integers.push_back(*element.value<std::int64_t>());
          if (auto bad = check_bounds(spec, static_cast<double>(integers.back()))) return {std::nullopt, where + *bad};
        } else if (spec.kind == ValueKind::real_list) {
          const auto value = as_number(element);
          if (!value) return {std::nullopt, where + "must be a number, got " + describe(element)};
          if (auto bad = check_bounds(spec, *value)) return {std::nullopt, where + *bad};
          reals.push_back(*value);
        } else {
          if (!element.is_string()) return {std::nullopt, where + "must be a string, got " + describe(element)};
          strings.push_back(*element.value<std::string>());
          if (auto bad = check_choice(spec, strings.back())) return {std::nullopt, where + *bad};
        }
      }
      if (spec.kind == ValueKind::integer_list) return {ConfigValue{std::move(integers)}, {}};
      if (spec.kind == ValueKind::real_list) return {ConfigValue{std::move(reals)}, {}};
      return {ConfigValue{std::move(strings)}, {}};
    }
  }
  return {std::nullopt, "unsupported value kind"};
}

std::vector<std::string> key_names(const ConfigSchema& schema) {
  std::vector<std::string> names;
  for (const auto& key : schema.keys()) names.push_back(key.name);
  return names;
}

bool is_section(const ConfigSchema& schema, const std::string& prefix) {
  for (const auto& key : schema.keys()) {
    if (key.name.size() > prefix.size() && key.name.compare(0, prefix.size(), prefix) == 0 &&
        key.name[prefix.size()] == '.') {
      return true;
    }
  }
  return false;
}

std::string unknown_key_message(const std::string& name, const ConfigSchema& schema, const std::string& subject) {
  std::string message = "unknown key '" + name + "'";
  if (!subject.empty()) message += " for " + subject;
  if (auto guess = nearest(name, key_names(schema))) {
    message += " (did you mean '" + *guess + "'?)";
  } else {
    // Also try the last component alone: "widht" -> "model.width".
    const auto dot = name.rfind('.');
    const std::string tail = dot == std::string::npos ? name : name.substr(dot + 1);
    for (const auto& key : schema.keys()) {
      const auto key_dot = key.name.rfind('.');
      const std::string key_tail = key_dot == std::string::npos ? key.name : key.name.substr(key_dot + 1);
      if (edit_distance(tail, key_tail) <= 1) {
        message += " (did you mean '" + key.name + "'?)";
        break;
      }
    }
  }
  return message;
}

// Converts every key of table (recursing into sections); `seen` collects the schema
// keys present, valid or not, so an invalid key is not also reported as missing.
void walk(const toml::table& table, const std::string& prefix, const ConfigSchema& schema, const std::string& subject,
          Config& config, std::set<std::string>& seen, std::vector<ConfigDiagnostic>& diagnostics,
          const std::set<std::string>& ignored) {
  for (auto&& [key, node] : table) {
    const std::string name = prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    if (ignored.contains(name)) continue;
    if (const ConfigKeySpec* spec = schema.find(name)) {
      seen.insert(name);
      Converted converted = convert(*spec, node);
      if (converted.value) {
        config.set(name, std::move(*converted.value), location_of(node));
      } else {
        const std::string whose = subject.empty() ? std::string() : " for " + subject;
        diagnostics.push_back({location_of(node), "key '" + name + "'" + whose + " " + converted.error});
      }
    } else if (node.is_table() && is_section(schema, name)) {
      walk(*node.as_table(), name, schema, subject, config, seen, diagnostics, ignored);
    } else {
      diagnostics.push_back({location_of(key.source()), unknown_key_message(name, schema, subject)});
    }
  }
}

}  // namespace

ConfigErrors::ConfigErrors(std::vector<ConfigDiagnostic> diagnostics)
    : std::runtime_error(join_lines(diagnostics)), diagnostics_(std::move(diagnostics)) {}

std::string location_of(const toml::source_region& region) {
  const std::string file = region.path ? *region.path : std::string("<input>");
  return file + ":" + std::to_string(region.begin.line) + ":" + std::to_string(region.begin.column);
}

std::string location_of(const toml::node& node) { return location_of(node.source()); }

toml::table parse_toml_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw ConfigErrors({{path.string(), "no such file"}});
  }
  try {
    return toml::parse_file(path.string());
  } catch (const toml::parse_error& e) {
    throw ConfigErrors({{location_of(e.source()), "TOML syntax error: " + std::string(e.description())}});
  }
}

toml::table parse_toml_text(std::string_view text, const std::string& source_name) {
  try {
    return toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw ConfigErrors({{location_of(e.source()), "TOML syntax error: " + std::string(e.description())}});
  }
}

// Gives every schema key the table does not set its default, or reports it missing.
static void fill_defaults(Config& config, const ConfigSchema& schema, const std::set<std::string>& seen,
                          const std::string& location, const std::string& subject,
                          std::vector<ConfigDiagnostic>& diagnostics) {
  for (const auto& key : schema.keys()) {
    if (config.contains(key.name) || seen.contains(key.name)) continue;
    if (key.default_value) {
      config.set(key.name, *key.default_value, "default");
    } else {
      diagnostics.push_back({location, "missing required key '" + key.name + "'" +
                                           (subject.empty() ? std::string() : " for " + subject) + " (" +
                                           key.description + ")"});
    }
  }
}

static std::string trimmed(const std::string& text) {
  const auto first = text.find_first_not_of(" \t");
  const auto last = text.find_last_not_of(" \t");
  return first == std::string::npos ? std::string() : text.substr(first, last - first + 1);
}

// The key of a "key=value" assignment, trimmed; the whole text trimmed without '='.
static std::string override_key(const std::string& assignment) {
  return trimmed(assignment.substr(0, assignment.find('=')));
}

// The same entries in the schema's order, so dumps and hashes do not depend on the
// order of a file or of --set options.
static Config in_schema_order(const Config& config, const ConfigSchema& schema) {
  Config ordered;
  for (const auto& key : schema.keys()) {
    for (const auto& entry : config.entries()) {
      if (entry.name == key.name) ordered.set(entry.name, entry.value, entry.origin);
    }
  }
  return ordered;
}

Config defaults_of(const ConfigSchema& schema, const std::string& location, const std::string& subject,
                   std::vector<ConfigDiagnostic>& diagnostics, const std::set<std::string>& supplied) {
  Config config;
  fill_defaults(config, schema, supplied, location, subject, diagnostics);
  return config;
}

Config validate_table(const toml::table& table, const ConfigSchema& schema, const std::string& table_location,
                      const std::string& subject, std::vector<ConfigDiagnostic>& diagnostics,
                      const std::set<std::string>& supplied, const std::set<std::string>& ignored) {
  Config config;
  std::set<std::string> seen = supplied;
  walk(table, "", schema, subject, config, seen, diagnostics, ignored);
  fill_defaults(config, schema, seen, table_location, subject, diagnostics);
  return in_schema_order(config, schema);
}

void apply_override(Config& config, const ConfigSchema& schema, const std::string& assignment,
                    const std::string& subject, std::vector<ConfigDiagnostic>& diagnostics) {
  const std::string location = "--set " + assignment;
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    diagnostics.push_back({location, "expected key=value"});
    return;
  }
  const std::string name = override_key(assignment);
  const std::string value_text = trimmed(assignment.substr(eq + 1));
  const ConfigKeySpec* spec = schema.find(name);
  if (spec == nullptr) {
    diagnostics.push_back({location, unknown_key_message(name, schema, subject)});
    return;
  }
  toml::table parsed;
  try {
    parsed = toml::parse("value = " + value_text, std::string_view(location));
  } catch (const toml::parse_error&) {
    if (spec->kind != ValueKind::string) {
      diagnostics.push_back({location, "key '" + name + "' must be " + to_string(spec->kind) + ", got '" +
                                           value_text + "', which is not a TOML value"});
      return;
    }
    parsed.insert_or_assign("value", value_text);  // a bare word is a string
  }
  // A string key takes the word as written: "nan", "inf" or "true" are TOML values of
  // other types, but `--set mode=nan` means the string.
  if (spec->kind == ValueKind::string && !parsed.get("value")->is_string()) {
    parsed.insert_or_assign("value", value_text);
  }
  Converted converted = convert(*spec, *parsed.get("value"));
  if (!converted.value) {
    diagnostics.push_back({location, "key '" + name + "' " + converted.error});
    return;
  }
  config.set(name, std::move(*converted.value), location);
}

Config build_config(const ConfigSchema& schema, const std::filesystem::path& file,
                    const std::vector<std::string>& overrides, const std::string& location,
                    const std::string& subject) {
  std::vector<ConfigDiagnostic> diagnostics;
  // A required key may come from --set alone; a malformed assignment is reported below.
  std::set<std::string> supplied;
  for (const auto& assignment : overrides) supplied.insert(override_key(assignment));
  Config config = file.empty() ? defaults_of(schema, location, subject, diagnostics, supplied)
                               : validate_table(parse_toml_file(file), schema, file.string() + ":1:1", subject,
                                                diagnostics, supplied);
  for (const auto& assignment : overrides) apply_override(config, schema, assignment, subject, diagnostics);
  throw_if_any(std::move(diagnostics));
  return in_schema_order(config, schema);
}

ConfigErrors located(const ConfigError& error, const Config& config, const std::string& fallback,
                     const std::string& subject) {
  const bool written = config.contains(error.key()) && config.origin(error.key()) != "default";
  return ConfigErrors({{written ? config.origin(error.key()) : fallback, subject + ": " + error.what()}});
}

void throw_if_any(std::vector<ConfigDiagnostic> diagnostics) {
  if (!diagnostics.empty()) throw ConfigErrors(std::move(diagnostics));
}

}  // namespace gambench::host
