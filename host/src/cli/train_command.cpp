// gambench train: a policy plugin trained on demonstration files, saved as a checkpoint
// directory with the host's own record (commit, fingerprint, data, config, wall time).
#include <iostream>

#include "cli/command.hpp"
#include "config/config_loader.hpp"
#include "evaluation/training_run.hpp"

namespace gambench::cli {
namespace {

struct TrainOptions {
  std::string policy;
  std::vector<std::filesystem::path> data;
  std::filesystem::path out;
  std::filesystem::path config;
  std::vector<std::string> overrides;
  bool force = false;
};

int train(const GlobalOptions& options, const TrainOptions& train) {
  const host::PluginRegistry registry = load_plugins(options);
  const host::PluginRecord* record = registry.find(PluginKind::policy, train.policy);
  if (record == nullptr) throw host::ConfigErrors({{"--policy " + train.policy, registry.not_found(PluginKind::policy, train.policy).details}});
  const Config config = host::build_config(record->schema, train.config, train.overrides, "--policy " + train.policy,
                                           "policy '" + train.policy + "'");
  host::TrainedCheckpoint trained;
  {
    host::ConsoleProgress progress;
    trained = host::train_checkpoint(registry, train.policy, config, train.data, train.out,
                                     "gambench train --policy " + train.policy, progress, train.force);
  }
  std::cout << "wrote checkpoint " << train.out.string();
  for (const auto& m : trained.summary.metrics) std::cout << " " << m.name << "=" << m.value;
  std::cout << " (" << trained.seconds << " s)\n";
  return kExitOk;
}

}  // namespace

void add_train_command(CLI::App& app, const GlobalOptions& options, Runner& run) {
  auto* command = app.add_subcommand("train", "train a policy plugin on demonstration files");
  auto train_options = std::make_shared<TrainOptions>();
  command->add_option("--policy", train_options->policy, "policy plugin name")->required();
  command->add_option("--data", train_options->data, "demonstration .hdf5 file (repeatable)")->required();
  command->add_option("--out", train_options->out, "checkpoint directory to write")->required();
  command->add_option("--config", train_options->config, "TOML file of the policy's config keys");
  command->add_option("--set", train_options->overrides, "config override key=value (repeatable)");
  command->add_flag("--force", train_options->force,
                    "replace whatever is at --out (a checkpoint or an empty folder is replaced without it; an "
                    "input file never is)");
  command->callback([&options, &run, train_options] { run = [&options, train_options] { return train(options, *train_options); }; });
}

}  // namespace gambench::cli
