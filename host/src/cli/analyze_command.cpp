// gambench analyze: a trained policy's embeddings over evaluation episodes, with the
// canonical shape of every chunk it executed (chunks.h5), and the representation
// analyses of them: t-SNE, latent and physical RDMs, Spearman rho, silhouette.
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/command.hpp"
#include "config/config_loader.hpp"
#include "config/output_paths.hpp"
#include "evaluation/chunk_records.hpp"
#include "evaluation/training_run.hpp"
#include "files/run_metadata.hpp"
#include "report/report_pages.hpp"

namespace gambench::cli {
namespace {

struct AnalyzeOptions {
  std::string policy;
  std::filesystem::path checkpoint, out;
  std::vector<std::string> tasks, task_overrides;
  int noise_seeds = 1;
  std::string saf_axes = "principal";
  bool force = false;
};

int analyze(const GlobalOptions& options, const AnalyzeOptions& analyze) {
  const host::PluginRegistry registry = load_plugins(options);
  const auto policy = host::load_trained_policy(registry, analyze.policy, analyze.checkpoint);
  const std::filesystem::path file = analyze.out / "chunks.h5";
  if (std::filesystem::exists(file) && !analyze.force) {
    throw host::ConfigErrors({{"--out " + analyze.out.string(), file.string() + " exists (give --force to replace it)"}});
  }
  std::filesystem::create_directories(analyze.out);
  host::EvaluationRequest request;
  request.tasks = analyze.tasks;
  for (int s = 0; s < analyze.noise_seeds; ++s) request.noise_seeds.push_back(s);
  request.task_overrides = analyze.task_overrides;
  const host::ChunkRecordSet records =
      host::record_chunks(registry, *policy, analyze.policy, request, host::episode_counter_on_stderr());
  host::write_chunk_file(file, records,
                         {analyze.policy, analyze.checkpoint.string(), analyze.saf_axes, host::git_commit(),
                          host::task_grids_json(registry, analyze.tasks, analyze.task_overrides)});
  std::cout << "wrote " << file.string() << ": " << records.chunks.size() << " chunks of "
            << records.episodes.size() << " episodes (" << records.short_chunks_dropped
            << " cut short by an episode's end dropped)\n";
  const host::PagesOutcome analysis = host::write_representation_analysis(file, analyze.out);
  (analysis.written ? std::cout : std::cerr) << (analysis.written ? "" : "warning: ") << analysis.message << "\n";
  return kExitOk;
}

}  // namespace

void add_analyze_command(CLI::App& app, const GlobalOptions& options, Runner& run) {
  auto* command = app.add_subcommand(
      "analyze", "a policy's embeddings over evaluation episodes and the paper's representation analyses of them");
  auto analyze_options = std::make_shared<AnalyzeOptions>();
  command->add_option("--policy", analyze_options->policy, "policy plugin name")->required();
  command->add_option("--checkpoint", analyze_options->checkpoint, "checkpoint directory")->required();
  command->add_option("--task", analyze_options->tasks, "task plugin name (repeatable)")->required();
  command->add_option("--noise-seeds", analyze_options->noise_seeds, "repeat each grid with this many noise seeds")
      ->check(CLI::Range(1, 1000));
  command->add_option("--out", analyze_options->out, "folder for chunks.h5, analysis.json and the figures")->required();
  command->add_option("--saf-axes", analyze_options->saf_axes,
                      "SAF basis of the executed chunks' canonical shapes: principal (the paper's), motion, upright "
                      "or heading");
  command->add_option("--set", analyze_options->task_overrides, "task config override key=value (repeatable)");
  command->add_flag("--force", analyze_options->force, "replace an existing chunks.h5");
  command->callback([&options, &run, analyze_options] {
    run = [&options, analyze_options] { return analyze(options, *analyze_options); };
  });
}

}  // namespace gambench::cli
