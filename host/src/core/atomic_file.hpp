// Writes that are all-or-nothing: a temporary file in the same folder, renamed into
// place, so a killed run never leaves a half-written artefact under its final name.
#pragma once

#include <filesystem>
#include <string_view>

namespace gambench::host {

void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace gambench::host
