#include "cli/text_columns.hpp"

#include <algorithm>
#include <sstream>

namespace gambench::cli {
namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream stream(text);
  std::string line;
  while (std::getline(stream, line)) lines.push_back(line);
  if (lines.empty()) lines.emplace_back();
  return lines;
}

// Columns on a terminal: one per UTF-8 code point (a label's ✓ and ✗ are three bytes).
std::size_t display_width(const std::string& text) {
  return static_cast<std::size_t>(
      std::count_if(text.begin(), text.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

}  // namespace

std::string TextColumns::render() const {
  // Width from each cell's first line; only the last column may hold several lines.
  std::vector<std::size_t> width(header_.size(), 0);
  auto measure = [&](const std::vector<std::string>& row) {
    for (std::size_t i = 0; i + 1 < row.size() && i < width.size(); ++i) {
      width[i] = std::max(width[i], display_width(lines_of(row[i]).front()));
    }
  };
  measure(header_);
  for (const auto& row : rows_) measure(row);

  std::string out;
  auto emit = [&](const std::vector<std::string>& row) {
    std::string indent;
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i + 1 < row.size()) {
        const std::string cell = lines_of(row[i]).front();
        out += cell + std::string(width[i] - display_width(cell) + 2, ' ');
        indent += std::string(width[i] + 2, ' ');
      } else {
        const auto lines = lines_of(row[i]);
        out += lines.front() + "\n";
        for (std::size_t l = 1; l < lines.size(); ++l) out += indent + lines[l] + "\n";
      }
    }
  };
  emit(header_);
  for (const auto& row : rows_) emit(row);
  return out;
}

}  // namespace gambench::cli
