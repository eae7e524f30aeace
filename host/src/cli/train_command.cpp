// gambench train: a policy plugin trained on demonstration files, saved as a checkpoint
// directory with the host's own record (commit, fingerprint, data, config, wall time).
#include <chrono>
#include <fstream>
#include <iostream>

#include "cli/command.hpp"
#include "core/atomic_file.hpp"
#include "core/config_loader.hpp"
#include "core/demo_file.hpp"
#include "core/run_metadata.hpp"

namespace gambench::cli {
namespace {

struct TrainOptions {
  std::string policy;
  std::vector<std::filesystem::path> data;
  std::filesystem::path out;
  std::filesystem::path config;
  std::vector<std::string> overrides;
};

// Prints one updating line: step, loss terms, samples/s, ETA.
class ConsoleProgress final : public Progress {
 public:
  void report(const ProgressUpdate& update) override {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = update.step > 0 ? elapsed * static_cast<double>(update.total - update.step) / update.step : 0;
    std::cerr << "\r" << update.stage << " " << update.step << "/" << update.total;
    for (const auto& metric : update.metrics) std::cerr << " " << metric.name << " " << metric.value;
    std::cerr << " | " << static_cast<long long>(update.samples_per_second) << " samples/s, eta "
              << static_cast<int>(eta) << " s   " << std::flush;
  }
  bool stop_requested() const override { return false; }
  ~ConsoleProgress() override { std::cerr << "\n"; }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// FNV-1a over the files' bytes: the data key a checkpoint records.
std::string data_key(const std::vector<std::filesystem::path>& files) {
  std::uint64_t hash = 1469598103934665603ULL;
  for (const auto& file : files) {
    std::ifstream in(file, std::ios::binary);
    char buffer[65536];
    while (in.read(buffer, sizeof(buffer)) || in.gcount() > 0) {
      for (std::streamsize i = 0; i < in.gcount(); ++i) hash = (hash ^ static_cast<unsigned char>(buffer[i])) * 1099511628211ULL;
    }
  }
  char text[17];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

int train(const GlobalOptions& options, const TrainOptions& train) {
  host::RunContext context;
  const host::PluginRegistry registry = load_plugins(options);
  const host::PluginRecord* record = registry.find(PluginKind::policy, train.policy);
  if (record == nullptr) throw host::ConfigErrors({{"--policy " + train.policy, registry.not_found(PluginKind::policy, train.policy).details}});
  const std::string subject = "policy '" + train.policy + "'";
  const Config config = host::build_config(record->schema, train.config, train.overrides, "--policy " + train.policy, subject);

  Dataset data;
  for (const auto& file : train.data) {
    Dataset part = host::read_demo_file(file);
    for (auto& demo : part.demos) data.demos.push_back(std::move(demo));
  }
  data.key = data_key(train.data);
  std::size_t steps = 0;
  for (const auto& demo : data.demos) steps += demo.actions.size();
  std::cerr << "training " << train.policy << " on " << data.demos.size() << " demos (" << steps << " steps) from "
            << train.data.size() << " file(s)\n";

  auto created = registry.create_policy(train.policy);
  if (!created.ok()) throw std::runtime_error(created.error().message());
  auto policy = std::move(created).value();
  TrainSummary summary;
  try {
    ConsoleProgress progress;
    summary = policy->train(data, config, progress);
  } catch (const ConfigError& e) {
    throw host::located(e, config, "--policy " + train.policy, subject);
  } catch (const std::exception& e) {
    throw std::runtime_error(subject + " train() failed: " + e.what());
  }
  // Save into a temporary sibling and rename, so a killed run leaves no half checkpoint.
  const std::filesystem::path temporary = train.out.string() + ".tmp";
  std::filesystem::remove_all(temporary);
  std::filesystem::create_directories(temporary);
  try {
    policy->save(temporary.string());
  } catch (const std::exception& e) {
    throw std::runtime_error(subject + " save() failed: " + e.what());
  }
  context.end = std::chrono::system_clock::now();
  context.command = "gambench train --policy " + train.policy;
  context.config = host::to_json(config);
  nlohmann::json files = nlohmann::json::array();
  for (const auto& f : train.data) files.push_back(f.string());
  nlohmann::json metrics = nlohmann::json::object();
  for (const auto& m : summary.metrics) metrics[m.name] = m.value;
  host::write_file_atomically(temporary / "host.json",
                              nlohmann::json{{"context", host::context_block(context)},
                                             {"data", {{"files", files}, {"key", data.key}, {"demos", data.demos.size()}}},
                                             {"metrics", metrics}}
                                      .dump(2));
  std::filesystem::remove_all(train.out);
  std::filesystem::rename(temporary, train.out);
  std::cout << "wrote checkpoint " << train.out.string();
  for (const auto& m : summary.metrics) std::cout << " " << m.name << "=" << m.value;
  std::cout << " (" << std::chrono::duration<double>(context.end - context.start).count() << " s)\n";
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
  command->callback([&options, &run, train_options] { run = [&options, train_options] { return train(options, *train_options); }; });
}

}  // namespace gambench::cli
