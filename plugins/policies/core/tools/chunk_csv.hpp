// Trajectory CSV files for gambench-saf: one waypoint per row, 7 columns (x, y, z,
// rx, ry, rz, gripper), an optional header row, and '#' comment lines that carry the
// SAF frame of a canonical file so it can be inverted later.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gambench::policy_core {

using Waypoint = std::array<double, 7>;

struct CsvFrame {
  std::array<double, 3> mu{};
  std::array<double, 9> basis{};  // row-major U
  double sigma = 0;
};

struct ChunkFile {
  std::vector<Waypoint> waypoints;
  std::optional<CsvFrame> frame;  // present in files written by canonicalisation
};

// Throws std::runtime_error naming the file and line of any malformed row.
ChunkFile read_chunk_csv(const std::filesystem::path& path);
void write_chunk_csv(const std::filesystem::path& path, const ChunkFile& file);

}  // namespace gambench::policy_core
