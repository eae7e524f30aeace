// Helpers for tests of broken task files: one line swapped for another, the problems a
// text is refused with, and the check that the first is located and says what it must.
#pragma once

#include <gtest/gtest.h>

#include <regex>
#include <stdexcept>
#include <string>
#include <vector>

#include "tabletop/task_file.hpp"

namespace gambench::tabletop::test {

inline std::string replaced(const std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test text has no '" + from + "'");
  return text.substr(0, at) + to + text.substr(at + from.size());
}

// The problems of a text read as broken.toml, or a failure if it was accepted.
inline std::vector<TaskFileProblem> problems_of(const std::string& text) {
  try {
    parse_task_text(text, "broken.toml");
  } catch (const TaskFileError& e) {
    return e.problems();
  }
  ADD_FAILURE() << "the broken file was accepted";
  return {};
}

// The first problem is at `line` of broken.toml and its message has every fragment;
// with `only`, it is the only one.
inline void expect_problem(const std::string& text, int line, const std::vector<std::string>& fragments,
                           bool only = true) {
  const auto problems = problems_of(text);
  ASSERT_FALSE(problems.empty());
  if (only) {
    EXPECT_EQ(problems.size(), 1u) << problems[0].message << " / " << problems.back().message;
  }
  EXPECT_TRUE(std::regex_match(problems[0].location, std::regex("broken\\.toml:" + std::to_string(line) + ":[0-9]+")))
      << problems[0].location << ": " << problems[0].message;
  for (const auto& fragment : fragments) {
    EXPECT_NE(problems[0].message.find(fragment), std::string::npos) << "'" << fragment << "' not in: " << problems[0].message;
  }
}

}  // namespace gambench::tabletop::test
