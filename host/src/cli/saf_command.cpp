// gambench saf: Schema-Affine Factorization of a user's trajectory CSV. The maths lives
// in the libtorch policy core, so the host runs the gambench-saf tool built beside it
// rather than linking libtorch itself.
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <cerrno>
#include <cstring>
#include <unistd.h>

#include "cli/command.hpp"
#include "process/saf_tool_runner.hpp"

namespace gambench::cli {
namespace {

struct SafOptions {
  std::string in, out, axes;
  bool inverse = false;
};

int run_saf_tool(const SafOptions& options) {
  const std::filesystem::path tool = host::saf_tool_path();
  std::vector<std::string> arguments = {tool.string(), "--in", options.in, "--out", options.out};
  if (options.inverse) arguments.push_back("--inverse");
  if (!options.axes.empty()) arguments.insert(arguments.end(), {"--axes", options.axes});
  std::vector<char*> argv;
  for (auto& argument : arguments) argv.push_back(argument.data());
  argv.push_back(nullptr);
  ::execv(tool.c_str(), argv.data());
  throw std::runtime_error("cannot run " + tool.string() + ": " + std::strerror(errno));
}

}  // namespace

void add_saf_command(CLI::App& app, Runner& run) {
  auto* command = app.add_subcommand(
      "saf", "Schema-Affine Factorization of a trajectory CSV (x,y,z,rx,ry,rz,gripper per row): prints mu, U, sigma");
  auto options = std::make_shared<SafOptions>();
  command->add_option("--in", options->in, "input CSV")->required();
  command->add_option("--out", options->out, "output CSV (canonical shape, with the frame in '# saf' lines)")->required();
  command->add_flag("--inverse", options->inverse, "map a canonical CSV written by 'gambench saf' back to the world");
  command->add_option("--axes", options->axes,
                      "basis U: principal (the paper's, the default here), motion, upright or heading (the gam "
                      "policies' default); see saf.axes")
      ->check(CLI::IsMember({"principal", "motion", "upright", "heading"}))
      ->excludes("--inverse");
  command->callback([&run, options] { run = [options] { return run_saf_tool(*options); }; });
}

}  // namespace gambench::cli
