// The representation analyses an experiment's [representation] section asks for: after
// the tables, `gambench analyze` (a child process, as cells are) on each listed
// variant's checkpoint, into results/<name>/representation/<variant>/, and a table of
// their numbers in results/<name>/representation/representation.md. Each variant's
// folder keeps the chunk file (chunks.h5) the analysis read, so the analyses re-draw
// from the results folder alone.
#pragma once

#include <string>
#include <vector>

#include "pipeline/pipeline_executor.hpp"

namespace gambench::host {

struct RepresentationOutcome {
  std::vector<std::string> analysed;  // variant ids
  std::vector<std::string> problems;  // a variant not analysed, and why
};

RepresentationOutcome run_representation_analyses(const PipelinePlan& plan, const ChildInvocation& children);

// Re-draws every analysis under RESULTS_DIR/representation/ from the chunk file kept
// in its folder (no policy, no plugin, no simulation), then representation.md. A folder
// without a chunk file is a problem named with its path; none at all analyses nothing.
RepresentationOutcome redraw_representation_analyses(const std::filesystem::path& results_dir);

// representation.md from each <variant>/analysis.json under `directory`; returns it.
std::string write_representation_table(const std::filesystem::path& directory, const std::vector<std::string>& variants);

}  // namespace gambench::host
