// gambench collect: expert demonstrations of one task into an HDF5 file. Failed
// demonstrations are discarded and counted; the file is written atomically at the end.
#include <chrono>
#include <iostream>

#include "cli/command.hpp"
#include "config/output_paths.hpp"
#include "evaluation/demo_collection.hpp"
#include "files/demo_file.hpp"
#include "plugin_loading/plugin_registry.hpp"
#include "process/progress_line.hpp"

namespace gambench::cli {
namespace {

struct CollectOptions {
  std::string task;
  int episodes = 50;
  int held_out = 0;
  std::filesystem::path out;
  std::uint64_t seed = 0;
  int image_size = 0;
  std::vector<std::string> overrides;
  bool force = false;
};

int collect(const GlobalOptions& options, const CollectOptions& collect) {
  host::check_output_path(collect.out, host::OutputKind::demo_file, {}, collect.force, "--out " + collect.out.string());
  const host::PluginRegistry registry = load_plugins(options);
  const auto start = std::chrono::steady_clock::now();
  host::ProgressLine progress = host::ProgressLine::on_stderr();
  const host::DemoCollection collection = host::collect_demonstrations(
      registry, {collect.task, collect.episodes, collect.held_out, collect.seed, collect.image_size, collect.overrides},
      progress);
  host::write_demo_file(collect.out, collection.file_info, collection.dataset);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const int attempts = collection.attempts;
  std::cout << "wrote " << collect.out.string() << ": " << collect.episodes << " demos";
  if (collect.held_out > 0) std::cout << " + " << collect.held_out << " held out";
  std::cout << " (" << collection.steps() << " steps), " << collection.discarded << " of " << attempts
            << " attempts discarded (" << (attempts ? 100.0 * (attempts - collection.discarded) / attempts : 0.0)
            << "% expert success), " << wall << " s\n";
  return kExitOk;
}

}  // namespace

void add_collect_command(CLI::App& app, const GlobalOptions& options, Runner& run) {
  auto* command = app.add_subcommand("collect", "record expert demonstrations of a task to HDF5");
  auto collect_options = std::make_shared<CollectOptions>();
  command->add_option("--task", collect_options->task, "task plugin name")->required();
  command->add_option("--episodes", collect_options->episodes, "successful demonstrations to keep")
      ->check(CLI::Range(1, 100000));
  command->add_option("--held-out", collect_options->held_out,
                      "further demonstrations, marked held out (mask/valid): kept out of training, measured after it")
      ->check(CLI::Range(0, 100000));
  command->add_option("--out", collect_options->out, "output .hdf5 file")->required();
  command->add_option("--seed", collect_options->seed, "seed of the first demonstration episode");
  command->add_option("--image-size", collect_options->image_size, "square RGB frames to record (0: state only)")
      ->check(CLI::Range(0, 1024));
  command->add_option("--set", collect_options->overrides, "task config override key=value (repeatable)");
  command->add_flag("--force", collect_options->force, "replace an --out file that is not an HDF5 file");
  command->callback([&options, &run, collect_options] {
    run = [&options, collect_options] { return collect(options, *collect_options); };
  });
}

}  // namespace gambench::cli
