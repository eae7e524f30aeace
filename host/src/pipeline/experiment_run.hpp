// A whole experiment run: plan what is missing, have an executor compute it, then
// collect the tables from the cache. `gambench run` is this with options parsed.
#pragma once

#include <string>

#include "pipeline/pipeline.hpp"
#include "pipeline/pipeline_executor.hpp"
#include "pipeline/representation_run.hpp"
#include "report/report.hpp"
#include "report/report_pages.hpp"

namespace gambench::host {

struct RunRequest {
  std::string command_line;  // recorded beside the tables
  bool from_cache = false;   // run nothing; write the tables from finished cells
  int jobs = 1;              // recorded in experiment.json
  // How the [representation] analyses are started; none without it.
  const ChildInvocation* children = nullptr;
};

struct RunOutcome {
  bool complete = false;  // every cell finished
  bool detached = false;  // submitted and not waited for; no tables written
  std::size_t failures = 0;
  ReportSummary report;
  PagesOutcome pages;  // figures/ and report.html beside the tables
  RepresentationOutcome representation;
};

// Progress and failures go to stderr; the tables are written under plan.results.
RunOutcome run_experiment(const PipelinePlan& plan, PipelineExecutor& executor, const RunRequest& request);

// The experiment's description, its finished cells (copied from the cache) and the
// tables, in plan.results: what `--from-cache` and a finished run both end with.
ReportSummary collect_results(const PipelinePlan& plan, double run_seconds, int jobs, const std::string& command);

}  // namespace gambench::host
