// gambench: the host program. Exit codes: 0 ok, 1 run failure, 2 usage or config error.
#include <exception>
#include <iostream>

#include "cli/command.hpp"
#include "config/config_loader.hpp"
#include "files/demo_file.hpp"

namespace gambench::cli {

host::PluginRegistry load_plugins(const GlobalOptions& options) {
  host::PluginRegistry registry;
  registry.scan(host::PluginRegistry::search_path(options.plugin_dirs));
  registry.scan_task_folders(options.task_dirs);
  return registry;
}

void add_time_limit_options(CLI::App* command, host::TimeLimits& limits) {
  command->add_option("--call-timeout", limits.call_seconds,
                      "seconds one policy.act() (or any plugin call of an episode) may take before the episode "
                      "is recorded as timed out and the command stops")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  command->add_option("--episode-timeout", limits.episode_seconds, "seconds one episode may take, likewise")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
}

}  // namespace gambench::cli

int main(int argc, char** argv) {
  using namespace gambench::cli;
  CLI::App app{"gambench: benchmark robot action representations on Bullet tasks"};
  app.require_subcommand(1);
  app.fallthrough();
  GlobalOptions options;
  app.add_option("--plugin-dir", options.plugin_dirs, "extra folder to load plugins from (repeatable)");
  app.add_option("--task-dir", options.task_dirs,
                 "extra folder of task files, searched recursively after GAMBENCH_TASK_PATH (repeatable)");

  Runner run;
  add_plugins_command(app, options, run);
  add_check_command(app, options, run);
  add_saf_command(app, run);
  add_expert_command(app, options, run);
  add_collect_command(app, options, run);
  add_render_command(app, options, run);
  add_train_command(app, options, run);
  add_eval_command(app, options, run);
  add_analyze_command(app, options, run);
  add_pipeline_commands(app, options, run);
  add_compare_command(app, run);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  }
  try {
    return run();
  } catch (const gambench::host::ConfigErrors& e) {
    std::cerr << e.what() << "\n";
    return kExitUsage;
  } catch (const gambench::host::DemoFileError& e) {
    std::cerr << "gambench: " << e.what() << "\n";  // bad input, as a bad option or file is
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "gambench: " << e.what() << "\n";
    return kExitRunFailure;
  }
}
