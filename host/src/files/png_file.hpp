// 8-bit RGB PNG files for people to look at (frames, snapshots).
#pragma once

#include <filesystem>

#include <gambench/types.hpp>

namespace gambench::host {

// Written to a temporary name and renamed; throws std::runtime_error naming the file.
void write_png(const std::filesystem::path& file, const Image& image);

}  // namespace gambench::host
