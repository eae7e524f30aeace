#include "table_reader.hpp"

#include <algorithm>
#include <gambench/suggest.hpp>
#include <sstream>

namespace gambench::tabletop {

std::string location_of(const toml::node& node) {
  const auto& region = node.source();
  const std::string file = region.path ? *region.path : std::string("<input>");
  return file + ":" + std::to_string(region.begin.line) + ":" + std::to_string(region.begin.column);
}

TableReader::TableReader(const toml::table& table, std::string what, Problems& problems)
    : table_(table), what_(std::move(what)), problems_(problems) {}

void TableReader::problem(const std::string& key, const std::string& message) {
  const toml::node* found = table_.get(key);
  problems_.push_back({found != nullptr ? location_of(*found) : location(), message});
}

const toml::node* TableReader::lookup(const std::string& key, const char* expected,
                                      bool (toml::node::*is)() const noexcept) {
  read_.insert(key);
  const toml::node* found = table_.get(key);
  if (found == nullptr) return nullptr;
  if (!(found->*is)()) {
    problems_.push_back({location_of(*found), what_ + ": '" + key + "' must be " + expected});
    return nullptr;
  }
  return found;
}

const toml::node* TableReader::node(const std::string& key) {
  read_.insert(key);
  return table_.get(key);
}

std::optional<std::string> TableReader::text(const std::string& key) {
  const toml::node* n = lookup(key, "a string", &toml::node::is_string);
  if (n == nullptr) return std::nullopt;
  return std::string(*n->value<std::string>());
}

std::optional<double> TableReader::real(const std::string& key) {
  const toml::node* n = lookup(key, "a number", &toml::node::is_number);
  if (n == nullptr) return std::nullopt;
  return *n->value<double>();
}

std::optional<std::int64_t> TableReader::integer(const std::string& key) {
  const toml::node* n = lookup(key, "an integer", &toml::node::is_integer);
  if (n == nullptr) return std::nullopt;
  return *n->value<std::int64_t>();
}

std::optional<bool> TableReader::boolean(const std::string& key) {
  const toml::node* n = lookup(key, "true or false", &toml::node::is_boolean);
  if (n == nullptr) return std::nullopt;
  return *n->value<bool>();
}

std::optional<std::vector<double>> TableReader::reals(const std::string& key, const std::vector<std::size_t>& sizes) {
  const toml::node* n = lookup(key, "an array of numbers", &toml::node::is_array);
  if (n == nullptr) return std::nullopt;
  std::vector<double> values;
  for (const auto& item : *n->as_array()) {
    if (!item.is_number()) {
      problems_.push_back({location_of(item), what_ + ": '" + key + "' must hold numbers only"});
      return std::nullopt;
    }
    values.push_back(*item.value<double>());
  }
  const bool size_ok = sizes.empty() ? !values.empty()
                                     : std::find(sizes.begin(), sizes.end(), values.size()) != sizes.end();
  if (!size_ok) {
    std::string allowed;
    for (std::size_t s : sizes) allowed += (allowed.empty() ? "" : " or ") + std::to_string(s);
    problems_.push_back({location_of(*n), what_ + ": '" + key + "' has " + std::to_string(values.size()) +
                                              " number(s), expected " + (allowed.empty() ? "at least 1" : allowed)});
    return std::nullopt;
  }
  return values;
}

std::optional<std::vector<std::string>> TableReader::texts(const std::string& key) {
  const toml::node* n = lookup(key, "an array of strings", &toml::node::is_array);
  if (n == nullptr) return std::nullopt;
  std::vector<std::string> values;
  for (const auto& item : *n->as_array()) {
    if (!item.is_string()) {
      problems_.push_back({location_of(item), what_ + ": '" + key + "' must hold strings only"});
      return std::nullopt;
    }
    values.emplace_back(*item.value<std::string>());
  }
  return values;
}

const toml::table* TableReader::subtable(const std::string& key) {
  const toml::node* n = lookup(key, "a table", &toml::node::is_table);
  return n == nullptr ? nullptr : n->as_table();
}

const toml::array* TableReader::array_of_tables(const std::string& key) {
  const toml::node* n = lookup(key, "an array of tables ([[...]])", &toml::node::is_array_of_tables);
  return n == nullptr ? nullptr : n->as_array();
}

double TableReader::bounded(const std::string& key, double fallback, double low, std::optional<double> high) {
  const auto value = real(key);
  if (!value) return fallback;
  if (*value < low || (high && *value > *high)) {
    std::ostringstream range;
    range << "[" << low << ", " << (high ? std::to_string(*high) : std::string("inf")) << "]";
    problem(key, what_ + ": '" + key + "' = " + std::to_string(*value) + " is outside " + range.str());
    return fallback;
  }
  return *value;
}

std::string TableReader::required_text(const std::string& key) {
  const bool present = table_.contains(key);
  const auto value = text(key);
  if (!present) problems_.push_back({location(), what_ + ": the key '" + key + "' is required"});
  return value.value_or("");
}

void TableReader::finish(const std::vector<std::string>& known_keys) {
  for (const auto& [key, value] : table_) {
    const std::string name(key.str());
    if (read_.contains(name)) continue;
    std::string message = what_ + ": unknown key '" + name + "'";
    if (const auto suggestion = nearest(name, known_keys)) message += "; did you mean '" + *suggestion + "'?";
    problems_.push_back({location_of(value), message});
  }
}

}  // namespace gambench::tabletop
