// gambench collect: expert demonstrations of one task into an HDF5 file. Failed
// demonstrations are discarded and counted; the file is written atomically at the end.
#include <chrono>
#include <iostream>

#include "cli/command.hpp"
#include "core/demo_file.hpp"
#include "core/output_paths.hpp"
#include "core/plugin_registry.hpp"
#include "core/rollout.hpp"
#include "core/run_metadata.hpp"
#include "core/progress_line.hpp"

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
  std::vector<std::string> overrides = collect.overrides;
  // A state-only task has no image_size key; asking it for frames is still an error.
  const host::PluginRecord* record = registry.find(PluginKind::task, collect.task);
  if (collect.image_size > 0 || (record != nullptr && record->schema.find("image_size") != nullptr)) {
    overrides.push_back("image_size=" + std::to_string(collect.image_size));
  }
  auto task = host::make_task(registry, collect.task, overrides);
  const TaskInfo info = task->info();
  Dataset dataset;
  // The held-out demos come after the training ones, from the same seed sequence, so the
  // first `episodes` demos are the same whether or not any are held out.
  const int wanted = collect.episodes + collect.held_out;
  int attempts = 0, discarded = 0;
  const auto start = std::chrono::steady_clock::now();
  host::ProgressLine progress = host::ProgressLine::on_stderr();
  // Give up after three times the requested number of attempts: an expert that fails
  // that often has a bug, and its data would not be trustworthy anyway.
  while (static_cast<int>(dataset.demos.size()) < wanted && attempts < 3 * wanted) {
    const std::uint64_t seed = collect.seed + static_cast<std::uint64_t>(attempts++);
    Demo demo;
    const auto outcome = host::run_expert_episode(*task, task->random_episode(seed), seed, &demo);
    if (!outcome.error.empty()) throw std::runtime_error("task '" + collect.task + "': " + outcome.error);
    if (outcome.success) {
      demo.held_out = static_cast<int>(dataset.demos.size()) >= collect.episodes;
      dataset.demos.push_back(std::move(demo));
    } else {
      ++discarded;
    }
    progress.update("collect " + collect.task, dataset.demos.size(), static_cast<std::size_t>(wanted), "demos",
                    std::to_string(discarded) + " discarded");
  }
  progress.finish();
  if (static_cast<int>(dataset.demos.size()) < wanted) {
    throw std::runtime_error("task '" + collect.task + "': only " + std::to_string(dataset.demos.size()) + " of " +
                             std::to_string(wanted) + " demonstrations succeeded in " +
                             std::to_string(attempts) + " attempts; nothing written");
  }
  host::DemoFileInfo file_info;
  file_info.task = info.name;
  file_info.instruction = info.instruction;
  file_info.env_args = {{"control_hz", info.control_hz}, {"physics_hz", info.physics_hz},
                        {"max_steps", info.max_steps},   {"image_size", collect.image_size}};
  file_info.metadata = {{"git_commit", host::git_commit()},
                        {"build_fingerprint", host::PluginRegistry::host_fingerprint()},
                        {"seed", collect.seed},
                        {"held_out", collect.held_out},
                        {"attempts", attempts},
                        {"discarded", discarded}};
  host::write_demo_file(collect.out, file_info, dataset);
  std::size_t steps = 0;
  for (const auto& demo : dataset.demos) steps += demo.actions.size();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "wrote " << collect.out.string() << ": " << collect.episodes << " demos";
  if (collect.held_out > 0) std::cout << " + " << collect.held_out << " held out";
  std::cout << " (" << steps << " steps), "
            << discarded << " of " << attempts << " attempts discarded ("
            << (attempts ? 100.0 * (attempts - discarded) / attempts : 0.0) << "% expert success), " << wall << " s\n";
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
