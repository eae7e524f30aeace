// The representation analyses an experiment's [representation] section asks for: after
// the tables, `gambench analyze` (a child process, as cells are) on each listed
// variant's checkpoint, into results/<name>/representation/<variant>/, and a table of
// their numbers in results/<name>/representation/representation.md.
#pragma once

#include <string>
#include <vector>

#include "core/pipeline_executor.hpp"

namespace gambench::host {

struct RepresentationOutcome {
  std::vector<std::string> analysed;  // variant ids
  std::vector<std::string> problems;  // a variant not analysed, and why
};

RepresentationOutcome run_representation_analyses(const PipelinePlan& plan, const ChildInvocation& children);

// representation.md from each <variant>/analysis.json under `directory`; returns it.
std::string write_representation_table(const std::filesystem::path& directory, const std::vector<std::string>& variants);

}  // namespace gambench::host
