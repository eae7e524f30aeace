// The pieces every subcommand shares: global options, exit codes, plugin loading.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "evaluation/episode_watch.hpp"
#include "plugin_loading/plugin_registry.hpp"

namespace gambench::cli {

enum ExitCode : int { kExitOk = 0, kExitRunFailure = 1, kExitUsage = 2 };

struct GlobalOptions {
  std::vector<std::filesystem::path> plugin_dirs;
  std::vector<std::filesystem::path> task_dirs;
};

// Scans the build's plugin folder, GAMBENCH_PLUGIN_PATH and --plugin-dir, then the
// task families' task files: their own, GAMBENCH_TASK_PATH's and --task-dir's.
host::PluginRegistry load_plugins(const GlobalOptions& options);

// --call-timeout and --episode-timeout (seconds), for the commands that run episodes.
void add_time_limit_options(CLI::App* command, host::TimeLimits& limits);

// Each subcommand registers itself and, when chosen, sets `run`.
using Runner = std::function<int()>;
void add_plugins_command(CLI::App& app, const GlobalOptions& options, Runner& run);
void add_check_command(CLI::App& app, const GlobalOptions& options, Runner& run);
void add_saf_command(CLI::App& app, Runner& run);
void add_expert_command(CLI::App& app, const GlobalOptions& options, Runner& run);
void add_collect_command(CLI::App& app, const GlobalOptions& options, Runner& run);
void add_render_command(CLI::App& app, const GlobalOptions& options, Runner& run);
void add_train_command(CLI::App& app, const GlobalOptions& options, Runner& run);
void add_eval_command(CLI::App& app, const GlobalOptions& options, Runner& run);
void add_analyze_command(CLI::App& app, const GlobalOptions& options, Runner& run);
void add_pipeline_commands(CLI::App& app, const GlobalOptions& options, Runner& run);
void add_compare_command(CLI::App& app, Runner& run);

}  // namespace gambench::cli
