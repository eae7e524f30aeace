// A policy trained on demonstration files and saved as a checkpoint directory, with
// the host's own record beside the plugin's (commit, fingerprint, data, config, wall
// time). Shared by `gambench train` and the cells of `gambench run`.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <gambench/policy.hpp>
#include <memory>
#include <string>
#include <vector>

#include "plugin_loading/plugin_registry.hpp"
#include "process/progress_line.hpp"

namespace gambench::host {

// FNV-1a over the files' bytes, 16 hex digits: the data key a checkpoint records.
std::string file_content_key(const std::vector<std::filesystem::path>& files);

// Which demos of each file a policy trains on: the first `training` training demos and
// the first `held_out` held-out ones; unset, all of them.
struct DemoSelection {
  std::optional<std::size_t> training, held_out;
};

// The selected demos of every file, keyed by file_content_key (and the selection, when
// it leaves demos out). Throws naming the file when it holds fewer than selected.
Dataset read_demo_files(const std::vector<std::filesystem::path>& files, const DemoSelection& selection = {});

// Training's progress on stderr through the one progress format: per stage, its step,
// loss terms and samples/s, with the rate timed from the stage's first report.
class ConsoleProgress final : public Progress {
 public:
  void report(const ProgressUpdate& update) override;
  bool stop_requested() const override { return false; }

 private:
  std::string stage_;
  ProgressLine line_ = ProgressLine::on_stderr();
};

struct TrainedCheckpoint {
  TrainSummary summary;
  double seconds = 0;
};

// Trains `policy_name` with `config` on the files and saves to `out` through a
// temporary sibling renamed into place, so a killed run leaves no half checkpoint.
// Before any work, `out` is checked: never one of the files, only a checkpoint (or
// empty folder) is replaced unless `force`, and its folder must be writable. Plugin
// ConfigErrors are located against `config`; other plugin failures name the call
// (train() or save()).
TrainedCheckpoint train_checkpoint(const PluginRegistry& plugins, const std::string& policy_name, const Config& config,
                                   const std::vector<std::filesystem::path>& files, const std::filesystem::path& out,
                                   const std::string& command, Progress& progress, bool force = false,
                                   const DemoSelection& selection = {});

// The host's record of a checkpoint (host.json): written by train_checkpoint.
inline constexpr const char* kCheckpointRecord = "host.json";

// Checks that `dir` is a checkpoint the host wrote for `policy_name` before a plugin's
// load() sees it: the folder exists, holds a readable host.json, and that record names
// the same policy. Throws ConfigErrors located at `option` otherwise.
void check_checkpoint(const std::filesystem::path& dir, const std::string& policy_name, const std::string& option);

// A new object of policy `name` with `checkpoint` loaded: what eval, analyze and every
// cell evaluate. A ConfigErrors naming "--policy NAME" when the plugin cannot make one,
// or "--checkpoint DIR" with the plugin's message when its load() fails.
std::shared_ptr<Policy> load_trained_policy(const PluginRegistry& plugins, const std::string& name,
                                            const std::filesystem::path& checkpoint);

}  // namespace gambench::host
