// Left-aligned text columns for terminal tables; multi-line cells continue indented.
#pragma once

#include <string>
#include <vector>

namespace gambench::cli {

class TextColumns final {
 public:
  explicit TextColumns(std::vector<std::string> header) : header_(std::move(header)) {}
  void add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  std::string render() const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace gambench::cli
