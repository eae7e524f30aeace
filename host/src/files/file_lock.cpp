#include "files/file_lock.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <string>
#include <sys/file.h>
#include <unistd.h>

namespace gambench::host {

std::filesystem::path FileLock::lock_path_for(const std::filesystem::path& artefact) {
  return artefact.string() + ".lock";
}

FileLock::FileLock(const std::filesystem::path& artefact, const std::function<void(long holder)>& on_wait) {
  const std::filesystem::path path = lock_path_for(artefact);
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  // O_CLOEXEC: a child process must not inherit (and so prolong) the lock.
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot open lock file " + path.string() + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    if (errno != EWOULDBLOCK) {
      ::close(fd_);
      throw std::runtime_error("cannot lock " + path.string() + ": " + std::strerror(errno));
    }
    if (on_wait) {
      char text[32] = {};
      const ssize_t size = ::pread(fd_, text, sizeof(text) - 1, 0);
      on_wait(size > 0 ? std::strtol(text, nullptr, 10) : 0);
    }
    while (::flock(fd_, LOCK_EX) != 0) {
      if (errno != EINTR) {
        ::close(fd_);
        throw std::runtime_error("cannot lock " + path.string() + ": " + std::strerror(errno));
      }
    }
  }
  const std::string holder = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t written = ::pwrite(fd_, holder.data(), holder.size(), 0);
  }
}

FileLock::FileLock(FileLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

FileLock::~FileLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the descriptor releases the flock
}

}  // namespace gambench::host
