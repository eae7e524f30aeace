#include "evaluation/training_run.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>

#include <gambench/atomic_write.hpp>

#include <gambench/content_hash.hpp>
#include "config/config_loader.hpp"
#include "config/output_paths.hpp"
#include "files/demo_file.hpp"
#include "files/run_metadata.hpp"

namespace gambench::host {

std::string file_content_key(const std::vector<std::filesystem::path>& files) {
  Fnv1a hash;
  for (const auto& file : files) {
    std::ifstream in(file, std::ios::binary);
    char buffer[65536];
    while (in.read(buffer, sizeof(buffer)) || in.gcount() > 0) {
      hash.update(std::string_view(buffer, static_cast<std::size_t>(in.gcount())));
    }
  }
  return hash.hex();
}

namespace {

// Keeps the selected demos of one file, in their order; throws when it has too few.
void append_selected(Dataset& part, const std::filesystem::path& file, const DemoSelection& selection,
                     std::vector<Demo>& out) {
  std::size_t training = 0, held_out = 0;
  for (auto& demo : part.demos) {
    std::size_t& kept = demo.held_out ? held_out : training;
    const std::optional<std::size_t>& wanted = demo.held_out ? selection.held_out : selection.training;
    if (wanted && kept >= *wanted) continue;
    ++kept;
    out.push_back(std::move(demo));
  }
  if (selection.training && training < *selection.training) {
    throw std::runtime_error("demo file " + file.string() + " holds " + std::to_string(training) +
                             " training demos; " + std::to_string(*selection.training) + " are asked for");
  }
  if (selection.held_out && held_out < *selection.held_out) {
    throw std::runtime_error("demo file " + file.string() + " holds " + std::to_string(held_out) +
                             " held-out demos; " + std::to_string(*selection.held_out) + " are asked for");
  }
}

std::string selection_suffix(const DemoSelection& selection) {
  if (!selection.training && !selection.held_out) return "";
  auto count = [](const std::optional<std::size_t>& n) { return n ? std::to_string(*n) : std::string("all"); };
  return "/first-" + count(selection.training) + "+" + count(selection.held_out);
}

}  // namespace

Dataset read_demo_files(const std::vector<std::filesystem::path>& files, const DemoSelection& selection) {
  Dataset data;
  for (const auto& file : files) {
    Dataset part = read_demo_file(file);
    append_selected(part, file, selection, data.demos);
  }
  data.key = file_content_key(files) + selection_suffix(selection);
  return data;
}

void ConsoleProgress::report(const ProgressUpdate& update) {
  const auto step = static_cast<std::size_t>(std::max<std::int64_t>(update.step, 0));
  if (update.stage != stage_) {
    stage_ = update.stage;
    line_.restart(step);
  }
  std::string detail;
  char number[32];
  for (const auto& metric : update.metrics) {
    std::snprintf(number, sizeof(number), "%.4g", metric.value);
    detail += (detail.empty() ? "" : " ") + metric.name + " " + number;
  }
  std::snprintf(number, sizeof(number), "%.0f", update.samples_per_second);
  detail += std::string(detail.empty() ? "" : ", ") + number + " samples/s";
  line_.update(update.stage, step, static_cast<std::size_t>(std::max<std::int64_t>(update.total, 0)), "steps", detail);
}

namespace {

// host.json: what trained the checkpoint, on which data, and its training metrics.
std::string checkpoint_record(const std::string& policy_name, const PluginRegistry& plugins, const RunContext& context,
                              const Dataset& data, const std::vector<std::filesystem::path>& files,
                              const TrainSummary& summary) {
  nlohmann::json file_names = nlohmann::json::array();
  for (const auto& f : files) file_names.push_back(f.string());
  nlohmann::json metrics = nlohmann::json::object();
  for (const auto& m : summary.metrics) metrics[m.name] = m.value;
  return nlohmann::json{{"policy", policy_name},
                        {"plugin_fingerprint", plugins.find(PluginKind::policy, policy_name)->fingerprint},
                        {"context", context_block(context)},
                        {"data", {{"files", file_names}, {"key", data.key}, {"demos", data.demos.size()}}},
                        {"metrics", metrics}}
      .dump(2);
}

}  // namespace

TrainedCheckpoint train_checkpoint(const PluginRegistry& plugins, const std::string& policy_name, const Config& config,
                                   const std::vector<std::filesystem::path>& files, const std::filesystem::path& out,
                                   const std::string& command, Progress& progress, bool force,
                                   const DemoSelection& selection) {
  RunContext context;
  const std::string subject = "policy '" + policy_name + "'";
  check_output_path(out, OutputKind::checkpoint_directory, files, force, "--out " + out.string());
  const Dataset data = read_demo_files(files, selection);
  std::size_t steps = 0, held_out = 0;
  for (const auto& demo : data.demos) {
    if (demo.held_out) {
      ++held_out;
    } else {
      steps += demo.actions.size();
    }
  }
  std::cerr << "training " << policy_name << " on " << data.demos.size() - held_out << " demos (" << steps
            << " steps) from " << files.size() << " file(s)";
  if (held_out > 0) std::cerr << "; " << held_out << " held out, measured after training";
  std::cerr << "\n";
  auto created = plugins.create_policy(policy_name);
  if (!created.ok()) throw std::runtime_error(created.error().message());
  auto policy = std::move(created).value();
  TrainedCheckpoint result;
  try {
    result.summary = policy->train(data, config, progress);
  } catch (const ConfigError& e) {
    throw located(e, config, "--policy " + policy_name, subject);
  } catch (const std::exception& e) {
    throw std::runtime_error(subject + " train() failed: " + e.what());
  }
  const std::filesystem::path temporary = temporary_path_for(out);
  std::filesystem::remove_all(temporary);
  std::filesystem::create_directories(temporary);
  context.end = std::chrono::system_clock::now();
  context.command = command;
  context.config = to_json(config);
  try {
    policy->save(temporary.string());
    write_file_atomically(temporary / kCheckpointRecord, checkpoint_record(policy_name, plugins, context, data, files,
                                                                           result.summary));
  } catch (const std::exception& e) {
    std::error_code ignored;
    std::filesystem::remove_all(temporary, ignored);
    throw std::runtime_error(subject + ": cannot write the checkpoint " + out.string() + ": " + e.what() +
                             (std::filesystem::exists(out) ? "; what was there before is kept" : ""));
  }
  // Only a checkpoint, an empty folder or (with force) what the user chose is here.
  std::filesystem::remove_all(out);
  rename_into_place(temporary, out);
  result.seconds = std::chrono::duration<double>(context.end - context.start).count();
  return result;
}

std::shared_ptr<Policy> load_trained_policy(const PluginRegistry& plugins, const std::string& name,
                                            const std::filesystem::path& checkpoint) {
  auto created = plugins.create_policy(name);
  if (!created.ok()) throw ConfigErrors({{"--policy " + name, created.error().details}});
  auto policy = std::move(created).value();
  try {
    policy->load(checkpoint.string());
  } catch (const std::exception& e) {
    throw ConfigErrors({{"--checkpoint " + checkpoint.string(), e.what()}});
  }
  return policy;
}

void check_checkpoint(const std::filesystem::path& dir, const std::string& policy_name, const std::string& option) {
  if (!std::filesystem::is_directory(dir)) {
    throw ConfigErrors({{option, std::filesystem::exists(dir) ? "is not a directory (a checkpoint is a folder)"
                                                              : "no such directory"}});
  }
  const std::filesystem::path record_path = dir / kCheckpointRecord;
  if (!std::filesystem::exists(record_path)) {
    throw ConfigErrors({{option, "is not a gambench checkpoint: it has no " + std::string(kCheckpointRecord) +
                                     " ('gambench train' writes one)"}});
  }
  std::ifstream in(record_path);
  const nlohmann::json record = nlohmann::json::parse(in, nullptr, false);
  if (record.is_discarded() || !record.is_object() || !record.contains("policy") || !record.at("policy").is_string()) {
    throw ConfigErrors({{record_path.string(), "unreadable checkpoint record: expected a JSON object naming its "
                                               "\"policy\" (written by 'gambench train')"}});
  }
  const std::string trained = record.at("policy").get<std::string>();
  if (trained != policy_name) {
    throw ConfigErrors({{option, "is a checkpoint of policy '" + trained + "', not of '" + policy_name + "'"}});
  }
}

}  // namespace gambench::host
