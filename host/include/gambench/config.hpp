// A plugin's configuration: the schema it declares, and the validated values the host
// hands it. The host checks TOML files and --set overrides against the schema (types,
// ranges, choices, unknown keys) and cites file:line:column; a plugin reads typed
// values and only checks rules that span several keys, throwing ConfigError.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "gambench/abi.hpp"

namespace gambench::inline GAMBENCH_ABI_NAMESPACE {

enum class ValueKind : std::uint32_t {
  boolean,
  integer,
  real,
  string,
  integer_list,
  real_list,
  string_list,
};

inline const char* to_string(ValueKind kind) {
  switch (kind) {
    case ValueKind::boolean: return "a boolean";
    case ValueKind::integer: return "an integer";
    case ValueKind::real: return "a number";
    case ValueKind::string: return "a string";
    case ValueKind::integer_list: return "a list of integers";
    case ValueKind::real_list: return "a list of numbers";
    case ValueKind::string_list: return "a list of strings";
  }
  return "?";
}

using ConfigValue = std::variant<bool, std::int64_t, double, std::string, std::vector<std::int64_t>,
                                 std::vector<double>, std::vector<std::string>>;

// Thrown by a plugin for a bad combination of values; the host adds the location.
class GAMBENCH_SDK_API ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string key, const std::string& message)
      : std::runtime_error(message), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

struct ConfigKeySpec {
  std::string name;  // dotted path, e.g. "model.width"
  ValueKind kind = ValueKind::real;
  std::optional<ConfigValue> default_value;  // nullopt: the key is required
  std::optional<double> minimum;             // inclusive; numbers and list elements
  std::optional<double> maximum;
  std::vector<std::string> choices;  // strings: the allowed values (empty: any)
  std::string description;
};

class ConfigSchema {
 public:
  ConfigSchema& add(ConfigKeySpec spec) {
    keys_.push_back(std::move(spec));
    return *this;
  }
  ConfigSchema& boolean(std::string name, bool default_value, std::string description) {
    return add({std::move(name), ValueKind::boolean, ConfigValue{default_value}, {}, {}, {},
                std::move(description)});
  }
  ConfigSchema& integer(std::string name, std::int64_t default_value, std::optional<double> minimum,
                        std::optional<double> maximum, std::string description) {
    return add({std::move(name), ValueKind::integer, ConfigValue{default_value}, minimum, maximum, {},
                std::move(description)});
  }
  ConfigSchema& real(std::string name, double default_value, std::optional<double> minimum,
                     std::optional<double> maximum, std::string description) {
    return add({std::move(name), ValueKind::real, ConfigValue{default_value}, minimum, maximum, {},
                std::move(description)});
  }
  ConfigSchema& string(std::string name, std::string default_value, std::string description) {
    return add({std::move(name), ValueKind::string, ConfigValue{std::move(default_value)}, {}, {}, {},
                std::move(description)});
  }
  ConfigSchema& choice(std::string name, std::string default_value, std::vector<std::string> choices,
                       std::string description) {
    return add({std::move(name), ValueKind::string, ConfigValue{std::move(default_value)}, {}, {},
                std::move(choices), std::move(description)});
  }

  const std::vector<ConfigKeySpec>& keys() const { return keys_; }
  const ConfigKeySpec* find(const std::string& name) const {
    for (const auto& key : keys_) {
      if (key.name == name) return &key;
    }
    return nullptr;
  }

 private:
  std::vector<ConfigKeySpec> keys_;
};

// Validated values, one per schema key, each with where it came from (for messages).
class Config {
 public:
  struct Entry {
    std::string name;
    ConfigValue value;
    std::string origin;  // "file.toml:3:9", "--set model.width=64" or "default"
  };

  void set(std::string name, ConfigValue value, std::string origin) {
    for (auto& entry : entries_) {
      if (entry.name == name) {
        entry.value = std::move(value);
        entry.origin = std::move(origin);
        return;
      }
    }
    entries_.push_back({std::move(name), std::move(value), std::move(origin)});
  }

  bool contains(const std::string& name) const { return find(name) != nullptr; }
  const std::vector<Entry>& entries() const { return entries_; }

  const std::string& origin(const std::string& name) const { return entry(name).origin; }

  bool boolean(const std::string& name) const { return get<bool>(name); }
  std::int64_t integer(const std::string& name) const { return get<std::int64_t>(name); }
  double real(const std::string& name) const { return get<double>(name); }
  const std::string& string(const std::string& name) const { return get<std::string>(name); }
  const std::vector<std::int64_t>& integer_list(const std::string& name) const {
    return get<std::vector<std::int64_t>>(name);
  }
  const std::vector<double>& real_list(const std::string& name) const {
    return get<std::vector<double>>(name);
  }
  const std::vector<std::string>& string_list(const std::string& name) const {
    return get<std::vector<std::string>>(name);
  }

 private:
  const Entry* find(const std::string& name) const {
    for (const auto& entry : entries_) {
      if (entry.name == name) return &entry;
    }
    return nullptr;
  }
  const Entry& entry(const std::string& name) const {
    const Entry* found = find(name);
    if (found == nullptr) throw ConfigError(name, "configuration has no key '" + name + "'");
    return *found;
  }
  template <typename T>
  const T& get(const std::string& name) const {
    const Entry& found = entry(name);
    if (const T* value = std::get_if<T>(&found.value)) return *value;
    throw ConfigError(name, "configuration key '" + name + "' read with the wrong type");
  }

  std::vector<Entry> entries_;
};

}  // namespace gambench::inline GAMBENCH_ABI_NAMESPACE
