// Writes that are all-or-nothing: an artefact is written under a temporary name in its
// own folder, then renamed into place, so a killed run never leaves a half-written file
// or folder under its final name. The one helper the host, the policies' tools and any
// plugin use for it. Header-only.
#pragma once

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <unistd.h>

#include "gambench/abi.hpp"

namespace gambench::inline GAMBENCH_ABI_NAMESPACE {

// "<path>.tmp.<pid>": the name an artefact is written under before rename_into_place.
// Per process, so two processes writing one artefact never share a temporary.
inline std::filesystem::path temporary_path_for(const std::filesystem::path& path) {
  return path.string() + ".tmp." + std::to_string(::getpid());
}

// Renames `from` (a file or folder) to `to`; on failure removes `from` and throws
// naming both.
inline void rename_into_place(const std::filesystem::path& from, const std::filesystem::path& to) {
  std::error_code ec;
  std::filesystem::rename(from, to, ec);
  if (!ec) return;
  std::error_code ignored;
  std::filesystem::remove_all(from, ignored);
  throw std::runtime_error("cannot move " + from.string() + " to " + to.string() + ": " + ec.message());
}

// `contents` as the file `path` (its folder created), all or nothing.
inline void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  const std::filesystem::path temporary = temporary_path_for(path);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + temporary.string());
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) {
      out.close();
      std::filesystem::remove(temporary);
      throw std::runtime_error("writing " + temporary.string() + " failed (disk full?)");
    }
  }
  rename_into_place(temporary, path);
}

}  // namespace gambench::inline GAMBENCH_ABI_NAMESPACE
