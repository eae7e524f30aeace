// An exclusive lock on a cache artefact, held by one process at a time (flock on a
// sibling ".lock" file), so two runs over one cache never compute the same key twice.
// The kernel drops the lock when its holder dies, even by SIGKILL.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace gambench::host {

class FileLock final {
 public:
  // Blocks until the lock on `artefact` is ours. If another process holds it,
  // `on_wait` is called first with that process's id (0 if unknown).
  FileLock(const std::filesystem::path& artefact, const std::function<void(long holder)>& on_wait = {});
  ~FileLock();
  FileLock(FileLock&& other) noexcept;
  FileLock& operator=(FileLock&&) = delete;
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

  static std::filesystem::path lock_path_for(const std::filesystem::path& artefact);

 private:
  int fd_ = -1;
};

}  // namespace gambench::host
