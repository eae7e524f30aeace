#include "chunk_csv.hpp"

#include <gambench/atomic_write.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gambench::policy_core {
namespace {

const char* kHeader = "x,y,z,rx,ry,rz,gripper";

std::vector<std::string> split(const std::string& line, char separator) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, separator)) fields.push_back(field);
  return fields;
}

bool parse_double(const std::string& text, double& value) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  value = std::strtod(begin, &end);
  while (end != nullptr && (*end == ' ' || *end == '\t' || *end == '\r')) ++end;
  return end != begin && end != nullptr && *end == '\0' && errno == 0;
}

// Parses "# saf <key>: v1 v2 ..." into values; returns false for other comments.
bool parse_frame_line(const std::string& line, CsvFrame& frame, int& seen) {
  std::istringstream in(line);
  std::string hash, tag, key;
  in >> hash >> tag >> key;
  if (hash != "#" || tag != "saf") return false;
  std::vector<double> values;
  double v;
  while (in >> v) values.push_back(v);
  if (key == "mu:" && values.size() == 3) {
    std::copy(values.begin(), values.end(), frame.mu.begin());
    seen |= 1;
  } else if (key == "basis:" && values.size() == 9) {
    std::copy(values.begin(), values.end(), frame.basis.begin());
    seen |= 2;
  } else if (key == "sigma:" && values.size() == 1) {
    frame.sigma = values[0];
    seen |= 4;
  } else {
    return false;
  }
  return true;
}

}  // namespace

ChunkFile read_chunk_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot open");
  ChunkFile file;
  CsvFrame frame;
  int seen = 0;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::string where = path.string() + ":" + std::to_string(number);
    if (line[0] == '#') {
      if (line.rfind("# saf", 0) == 0 && !parse_frame_line(line, frame, seen)) {
        throw std::runtime_error(where + ": malformed SAF frame line '" + line + "'");
      }
      continue;
    }
    const auto fields = split(line, ',');
    if (fields.size() != 7) {
      throw std::runtime_error(where + ": expected 7 columns (x,y,z,rx,ry,rz,gripper), got " +
                               std::to_string(fields.size()));
    }
    Waypoint waypoint;
    bool numeric = true;
    for (std::size_t i = 0; i < 7; ++i) numeric = numeric && parse_double(fields[i], waypoint[i]);
    if (!numeric) {
      // Before the first waypoint, a row of names is a header.
      if (file.waypoints.empty() && line.find_first_of("0123456789") == std::string::npos) continue;
      throw std::runtime_error(where + ": not a number in '" + line + "'");
    }
    for (std::size_t i = 0; i < 7; ++i) {
      if (!std::isfinite(waypoint[i])) {
        throw std::runtime_error(where + ": column " + std::to_string(i + 1) + " (" + split(kHeader, ',')[i] +
                                 ") is not a finite number: '" + fields[i] + "'");
      }
    }
    file.waypoints.push_back(waypoint);
  }
  if (file.waypoints.empty()) throw std::runtime_error(path.string() + ": no waypoints");
  if (seen == 7) file.frame = frame;
  else if (seen != 0) throw std::runtime_error(path.string() + ": incomplete SAF frame (need mu, basis and sigma)");
  return file;
}

void write_chunk_csv(const std::filesystem::path& path, const ChunkFile& file) {
  std::ostringstream out;
  out.precision(17);
  if (file.frame) {
    out << "# saf mu:";
    for (double v : file.frame->mu) out << " " << v;
    out << "\n# saf basis:";
    for (double v : file.frame->basis) out << " " << v;
    out << "\n# saf sigma: " << file.frame->sigma << "\n";
  }
  out << kHeader << "\n";
  for (const auto& waypoint : file.waypoints) {
    for (std::size_t i = 0; i < waypoint.size(); ++i) out << (i ? "," : "") << waypoint[i];
    out << "\n";
  }
  write_file_atomically(path, out.str());
}

}  // namespace gambench::policy_core
