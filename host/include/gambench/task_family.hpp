// The interface of a plugin that makes tasks from task files: one library, many tasks,
// each defined by data (the tabletop plugin reads TOML scenes). The host finds the
// files (the plugin's own folders, then GAMBENCH_TASK_PATH, then --task-dir) and
// registers each task under the name its file gives.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "gambench/task.hpp"

namespace gambench::inline GAMBENCH_ABI_NAMESPACE {

// One problem of a task file, where it was written.
struct TaskFileProblem {
  std::string location;  // "file.toml:12:5", or the file alone
  std::string message;
};

// Every problem of one task file; what() has one "location: message" line per problem.
class GAMBENCH_SDK_API TaskFileError : public std::runtime_error {
 public:
  explicit TaskFileError(std::vector<TaskFileProblem> problems)
      : std::runtime_error(join(problems)), problems_(std::move(problems)) {}
  const std::vector<TaskFileProblem>& problems() const { return problems_; }

 private:
  static std::string join(const std::vector<TaskFileProblem>& problems) {
    std::string text;
    for (const auto& p : problems) text += (text.empty() ? "" : "\n") + p.location + ": " + p.message;
    return text;
  }
  std::vector<TaskFileProblem> problems_;
};

class TaskFamily {
 public:
  virtual ~TaskFamily() = default;
  // The ending of the files this family reads, e.g. ".toml".
  virtual std::string file_extension() const = 0;
  // Folders searched (recursively) before GAMBENCH_TASK_PATH: the plugin's own task files.
  virtual std::vector<std::string> builtin_folders() const = 0;
  // A new task from the file, read and checked completely; a bad file throws
  // TaskFileError naming file:line:column. The task's info() gives its name.
  virtual std::unique_ptr<Task> create(const std::string& path) const = 0;
};

}  // namespace gambench::inline GAMBENCH_ABI_NAMESPACE
