// Checks of an output path made before the work that will fill it, so a typo never
// replaces a user's data and a folder that cannot be written fails in a second, not
// after an hour of training or evaluation.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace gambench::host {

// What a command writes at its output path, and so what it may replace there.
enum class OutputKind {
  checkpoint_directory,  // a folder with the host's host.json
  demo_file,             // an HDF5 file
  json_result,           // a JSON document with a "context" block
  json_lines,            // a file whose first line is a JSON value (traces)
};

// Throws ConfigErrors located at `option` (e.g. "--out ck") when `out`
// - is one of `inputs` (or holds one of them), whatever `force` says;
// - exists and is not of `kind` (another kind of file, or a non-empty folder that is
//   not a checkpoint), unless `force`; a folder where a file goes is always refused;
// - lies in a folder that cannot be created or written.
void check_output_path(const std::filesystem::path& out, OutputKind kind,
                       const std::vector<std::filesystem::path>& inputs, bool force, const std::string& option);

}  // namespace gambench::host
