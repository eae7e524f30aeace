// gambench compare: two rows of a recorded table, paired per task and per training seed.
#include <iostream>
#include <memory>
#include <stdexcept>

#include "cli/command.hpp"
#include "config/config_loader.hpp"
#include "report/row_comparison.hpp"

namespace gambench::cli {
namespace {

struct CompareOptions {
  std::filesystem::path results_dir;
  std::string first, second;
};

int run_compare(const CompareOptions& options) {
  if (!std::filesystem::exists(options.results_dir / "experiment.json")) {
    throw host::ConfigErrors({host::ConfigDiagnostic{
        options.results_dir.string(), "not a results directory (no experiment.json); 'gambench run' writes one"}});
  }
  try {
    const host::RowComparison comparison =
        host::compare_recorded_rows(options.results_dir, options.first, options.second);
    std::cout << host::render_row_comparison(comparison, options.results_dir.string());
    return kExitOk;
  } catch (const std::invalid_argument& e) {  // a row the table does not have: bad input
    std::cerr << "gambench compare: " << e.what() << "\n";
    return kExitUsage;
  }
}

}  // namespace

void add_compare_command(CLI::App& app, Runner& run) {
  auto* command = app.add_subcommand(
      "compare", "two rows of a recorded table, paired episode by episode: per task, per training seed and over "
                 "all, with both rates and the exact McNemar p-value");
  auto options = std::make_shared<CompareOptions>();
  command->add_option("results_dir", options->results_dir, "a table's folder, e.g. results/modes")->required();
  command->add_option("first", options->first, "a row (variant id), e.g. gam")->required();
  command->add_option("second", options->second, "the row to pair it with, e.g. regression")->required();
  command->callback([&run, options] { run = [options] { return run_compare(*options); }; });
}

}  // namespace gambench::cli
