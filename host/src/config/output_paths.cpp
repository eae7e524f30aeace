#include "config/output_paths.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "config/config_loader.hpp"

namespace gambench::host {
namespace {

namespace fs = std::filesystem;

bool is_hdf5(const fs::path& file) {
  static const char kSignature[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  char head[8] = {};
  std::ifstream in(file, std::ios::binary);
  return in.read(head, sizeof(head)) && std::memcmp(head, kSignature, sizeof(head)) == 0;
}

bool is_json_result(const fs::path& file) {
  std::ifstream in(file);
  const nlohmann::json document = nlohmann::json::parse(in, nullptr, false);
  return !document.is_discarded() && document.is_object() && document.contains("context");
}

bool starts_with_json_line(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line)) return fs::file_size(file) == 0;
  return !nlohmann::json::parse(line, nullptr, false).is_discarded();
}

const char* kind_name(OutputKind kind) {
  switch (kind) {
    case OutputKind::checkpoint_directory: return "a checkpoint directory";
    case OutputKind::demo_file: return "an HDF5 demonstration file";
    case OutputKind::json_result: return "a gambench JSON result";
    case OutputKind::json_lines: return "a JSON-lines file";
  }
  return "?";
}

// Whether what is at `out` may be replaced by an output of `kind`.
bool replaceable(const fs::path& out, OutputKind kind) {
  if (kind == OutputKind::checkpoint_directory) {
    if (!fs::is_directory(out)) return false;
    return fs::exists(out / "host.json") || fs::is_empty(out);
  }
  if (!fs::is_regular_file(out)) return false;
  switch (kind) {
    case OutputKind::demo_file: return is_hdf5(out);
    case OutputKind::json_result: return is_json_result(out);
    case OutputKind::json_lines: return starts_with_json_line(out);
    case OutputKind::checkpoint_directory: break;
  }
  return false;
}

bool same_or_inside(const fs::path& input, const fs::path& out) {
  std::error_code ec;
  if (fs::exists(input, ec) && fs::exists(out, ec) && fs::equivalent(input, out, ec)) return true;
  const fs::path a = fs::weakly_canonical(fs::absolute(input), ec), b = fs::weakly_canonical(fs::absolute(out), ec);
  // `out` is the input or one of its parent folders (replacing it would delete the input).
  auto ia = a.begin();
  for (auto ib = b.begin(); ib != b.end(); ++ib, ++ia) {
    if (ia == a.end() || *ia != *ib) return false;
  }
  return true;
}

}  // namespace

void check_output_path(const fs::path& out, OutputKind kind, const std::vector<fs::path>& inputs, bool force,
                       const std::string& option) {
  for (const auto& input : inputs) {
    if (!input.empty() && same_or_inside(input, out)) {
      throw ConfigErrors({{option, "is the input " + input.string() + " (or holds it); writing there would destroy "
                                   "it: choose another output path"}});
    }
  }
  std::error_code ec;
  if (fs::exists(out, ec)) {
    if (kind != OutputKind::checkpoint_directory && fs::is_directory(out)) {
      throw ConfigErrors({{option, "is a directory; give a file name"}});
    }
    if (!replaceable(out, kind) && !force) {
      throw ConfigErrors({{option, "exists and is not " + std::string(kind_name(kind)) +
                                   "; refusing to replace it (give --force to replace it anyway)"}});
    }
  }
  const fs::path folder = out.has_parent_path() ? out.parent_path() : fs::path(".");
  fs::create_directories(folder, ec);
  if (ec || !fs::is_directory(folder)) {
    throw ConfigErrors({{option, "cannot create the folder " + folder.string() + ": " +
                                 (ec ? ec.message() : std::string("not a directory"))}});
  }
  const fs::path probe = folder / (".gambench-write-probe-" + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    throw ConfigErrors({{option, "cannot write in the folder " + folder.string() + ": " + std::strerror(errno)}});
  }
  ::close(fd);
  fs::remove(probe, ec);
}

}  // namespace gambench::host
