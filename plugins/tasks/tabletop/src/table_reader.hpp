// Strict reading of one TOML table of a task file: every key read is marked, a wrong
// type is a located problem, and what was never read is an unknown key with the
// nearest known one suggested. Problems are collected, not thrown, so one pass reports
// all of a file's mistakes.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

#include <gambench/task_family.hpp>
#include <toml++/toml.h>

namespace gambench::tabletop {

using Problems = std::vector<TaskFileProblem>;

std::string location_of(const toml::node& node);

class TableReader final {
 public:
  // `what` names the table in messages ("object 'spoon'", "[layout]").
  TableReader(const toml::table& table, std::string what, Problems& problems);

  const toml::table& table() const { return table_; }
  std::string location() const { return location_of(table_); }
  const std::string& what() const { return what_; }
  Problems& problems() { return problems_; }
  // Adds a problem located at `key` if the table has it, else at the table.
  void problem(const std::string& key, const std::string& message);

  std::optional<std::string> text(const std::string& key);
  std::optional<double> real(const std::string& key);  // an integer is taken as a real
  std::optional<std::int64_t> integer(const std::string& key);
  std::optional<bool> boolean(const std::string& key);
  // An array of numbers; `sizes` lists the lengths allowed (empty: any, at least one).
  std::optional<std::vector<double>> reals(const std::string& key, const std::vector<std::size_t>& sizes = {});
  std::optional<std::vector<std::string>> texts(const std::string& key);
  const toml::table* subtable(const std::string& key);
  const toml::array* array_of_tables(const std::string& key);
  // The node as it is, for values of several forms; marks the key as read.
  const toml::node* node(const std::string& key);

  double real_or(const std::string& key, double fallback) { return real(key).value_or(fallback); }
  // A real in [low, high] (or above low when high is absent), else a problem and the fallback.
  double bounded(const std::string& key, double fallback, double low, std::optional<double> high = std::nullopt);
  std::string required_text(const std::string& key);

  // Reports every key that was never read, with the nearest read-able one suggested.
  void finish(const std::vector<std::string>& known_keys);

 private:
  const toml::node* lookup(const std::string& key, const char* expected, bool (toml::node::*is)() const noexcept);

  const toml::table& table_;
  std::string what_;
  Problems& problems_;
  std::set<std::string> read_;
};

}  // namespace gambench::tabletop
