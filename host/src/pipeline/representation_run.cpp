#include "pipeline/representation_run.hpp"

#include <algorithm>
#include <fstream>
#include <iostream>
#include <gambench/atomic_write.hpp>
#include <nlohmann/json.hpp>

#include "process/subprocess.hpp"
#include "report/report_pages.hpp"
#include "report/result_tables.hpp"

namespace gambench::host {
namespace fs = std::filesystem;

namespace {

std::string interval_text(const nlohmann::json& value, const char* key) {
  if (!value.contains(key) || !value[key].is_number()) return "-";
  const auto number = [](const nlohmann::json& v) { return v.is_number() ? format_fixed(v.get<double>(), 3) : "nan"; };
  return number(value[key]) + " [" + number(value.value("low", nlohmann::json())) + ", " +
         number(value.value("high", nlohmann::json())) + "]";
}

}  // namespace

RepresentationOutcome run_representation_analyses(const PipelinePlan& plan, const ChildInvocation& children) {
  RepresentationOutcome outcome;
  const auto& settings = plan.experiment.representation;
  if (settings.variants.empty()) return outcome;
  const fs::path root = plan.results / "representation";
  for (const auto& variant : settings.variants) {
    const CellPlan* cell = nullptr;
    for (const auto& c : plan.cells) {
      if (c.variant == variant && c.training_seed == settings.training_seed) cell = &c;
    }
    if (cell == nullptr || !fs::exists(cell->checkpoint / "manifest.json")) {
      outcome.problems.push_back(variant + ": no finished checkpoint at training seed " +
                                 std::to_string(settings.training_seed));
      continue;
    }
    const fs::path out = root / variant;
    fs::create_directories(out);
    std::cerr << "representation: analysing " << variant << " (training seed " << settings.training_seed << ")\n";
    const ProcessOutput result = run_program(children.analyze_argv(plan, *cell, settings.noise_seeds, out));
    write_file_atomically(out / "analyze.log", result.out + result.err);
    if (result.exit_code != 0 || !fs::exists(out / "analysis.json")) {
      outcome.problems.push_back(variant + ": gambench analyze exited " + std::to_string(result.exit_code) + " (see " +
                                 (out / "analyze.log").string() + ")");
      continue;
    }
    outcome.analysed.push_back(variant);
  }
  if (!outcome.analysed.empty()) write_representation_table(root, outcome.analysed);
  return outcome;
}

RepresentationOutcome redraw_representation_analyses(const fs::path& results_dir) {
  RepresentationOutcome outcome;
  const fs::path root = results_dir / "representation";
  if (!fs::is_directory(root)) return outcome;
  std::vector<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(root)) {
    if (entry.is_directory()) folders.push_back(entry.path());
  }
  std::sort(folders.begin(), folders.end());
  for (const auto& folder : folders) {
    const std::string variant = folder.filename().string();
    const fs::path chunks = folder / "chunks.h5";
    if (!fs::exists(chunks)) {
      outcome.problems.push_back(variant + ": no chunk file at " + chunks.string() +
                                 " (recorded before chunk files were kept; 'gambench run' records it again)");
      continue;
    }
    const PagesOutcome drawn = write_representation_analysis(chunks, folder);
    if (!drawn.written) {
      outcome.problems.push_back(variant + ": " + drawn.message);
      continue;
    }
    outcome.analysed.push_back(variant);
  }
  if (!outcome.analysed.empty()) write_representation_table(root, outcome.analysed);
  return outcome;
}

std::string write_representation_table(const fs::path& directory, const std::vector<std::string>& variants) {
  TextTable table;
  table.header = {"Variant", "chunks", "episodes", "silhouette of tasks [95%]", "RDM task", "Spearman rho [95%]"};
  for (const auto& variant : variants) {
    std::ifstream in(directory / variant / "analysis.json");
    const nlohmann::json a = nlohmann::json::parse(in, nullptr, false);
    if (a.is_discarded()) {
      table.rows.push_back({variant, "-", "-", "unreadable analysis.json", "-", "-"});
      continue;
    }
    const nlohmann::json rsa = a.value("rsa", nlohmann::json::object());
    table.rows.push_back({variant, std::to_string(a.value("chunks", 0)), std::to_string(a.value("episodes", 0)),
                          interval_text(a.value("silhouette", nlohmann::json::object()), "value"),
                          rsa.value("task", "-"), interval_text(rsa, "rho")});
  }
  const std::string markdown =
      "# Representation analyses\n\n"
      "Silhouette of the task labels in each policy's embedding space (cosine; bootstrap over episodes) and "
      "Spearman rho between the latent and physical RDMs (bootstrap over grid configurations); figures in each "
      "variant's folder (docs/representation.md). The paper reports rho = 0.2852 for GAM and 0.2571 for its "
      "baseline, without intervals.\n\n" +
      render_markdown(table);
  write_file_atomically(directory / "representation.md", markdown);
  return markdown;
}

}  // namespace gambench::host
