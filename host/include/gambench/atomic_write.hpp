// Writes that are all-or-nothing: an artefact is written under a temporary name in its
// own folder, then renamed into place, so a killed run never leaves a half-written file
// or folder under its final name. The one helper the host, the policies' tools and any
// plugin use for it. Header-only.
#pragma once

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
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

// Writes all `size` bytes at `data` to `fd`, continuing after short writes and
// interrupts. Returns 0, or the errno of the write that failed, read at once (a short
// write of 0 bytes counts as ENOSPC), so the caller can say why.
inline int write_fully(int fd, const void* data, std::size_t size) noexcept {
  const char* next = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t written = ::write(fd, next, size);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) return written < 0 ? errno : ENOSPC;
    next += written;
    size -= static_cast<std::size_t>(written);
  }
  return 0;
}

// `contents` as the file `path` (its folder created), all or nothing. A failed write
// (a full disk) names its cause and leaves what was at `path` before untouched.
inline void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  const std::filesystem::path temporary = temporary_path_for(path);
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw std::runtime_error("cannot write " + temporary.string() + ": " + std::strerror(errno));
  int error = write_fully(fd, contents.data(), contents.size());
  // close() can report a failed write-back on file systems that defer it (NFS).
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw std::runtime_error("writing " + path.string() + " failed: " + std::strerror(error) +
                             "; " + path.string() + " is left as it was");
  }
  rename_into_place(temporary, path);
}

}  // namespace gambench::inline GAMBENCH_ABI_NAMESPACE
