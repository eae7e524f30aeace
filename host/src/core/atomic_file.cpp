#include "core/atomic_file.hpp"

#include "core/output_paths.hpp"

#include <fstream>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace gambench::host {

void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  namespace fs = std::filesystem;
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  const fs::path temporary = path.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + temporary.string());
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) {
      fs::remove(temporary);
      throw std::runtime_error("writing " + temporary.string() + " failed (disk full?)");
    }
  }
  rename_into_place(temporary, path);
}

}  // namespace gambench::host
