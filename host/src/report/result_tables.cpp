#include "report/result_tables.hpp"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <gambench/atomic_write.hpp>
#include "report/statistics.hpp"

namespace gambench::host {

std::string format_rate_cell(std::int64_t successes, std::int64_t trials) {
  const Interval interval = wilson_interval(successes, trials);
  const double rate = trials > 0 ? 100.0 * static_cast<double>(successes) / static_cast<double>(trials) : 0.0;
  char buffer[96];
  std::snprintf(buffer, sizeof(buffer), "%.1f [%.1f, %.1f] (%lld)", rate, 100.0 * interval.low,
                100.0 * interval.high, static_cast<long long>(trials));
  return buffer;
}

std::string format_p_value(double p) {
  char text[32];
  std::snprintf(text, sizeof(text), p < 0.001 ? "%.1e" : "%.3f", p);
  return text;
}

std::string read_file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot be read");
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

nlohmann::json read_json_file(const std::filesystem::path& path) {
  nlohmann::json j = nlohmann::json::parse(read_file_bytes(path), nullptr, false);
  if (j.is_discarded()) throw std::runtime_error(path.string() + ": not valid JSON");
  return j;
}

std::string format_minutes(double seconds) {
  const int s = static_cast<int>(seconds);
  return std::to_string(s / 60) + "m" + (s % 60 < 10 ? "0" : "") + std::to_string(s % 60) + "s";
}

std::string format_fixed(double value, int digits) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.*f", digits, value);
  return text;
}

namespace {

void check_shape(const TextTable& table) {
  for (const auto& row : table.rows) {
    if (row.size() != table.header.size()) {
      throw std::invalid_argument("table row has " + std::to_string(row.size()) + " cells, header has " +
                                  std::to_string(table.header.size()));
    }
  }
}

std::string markdown_cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string markdown_row(const std::vector<std::string>& cells) {
  std::string line = "|";
  for (const auto& cell : cells) line += " " + markdown_cell(cell) + " |";
  return line + "\n";
}

std::string csv_row(const std::vector<std::string>& cells) {
  std::string line;
  for (std::size_t i = 0; i < cells.size(); ++i) line += (i ? "," : "") + csv_field(cells[i]);
  return line + "\n";
}

}  // namespace

std::string render_markdown(const TextTable& table) {
  check_shape(table);
  std::string out = markdown_row(table.header);
  out += "|";
  for (std::size_t i = 0; i < table.header.size(); ++i) out += i == 0 ? " --- |" : " ---: |";
  out += "\n";
  for (const auto& row : table.rows) out += markdown_row(row);
  return out;
}

std::string render_csv(const TextTable& table) {
  check_shape(table);
  std::string out = csv_row(table.header);
  for (const auto& row : table.rows) out += csv_row(row);
  return out;
}

void write_json_result(const std::filesystem::path& path, const RunContext& context, const nlohmann::json& data) {
  const nlohmann::json document = {{"context", context_block(context)}, {"data", data}};
  write_file_atomically(path, document.dump(2) + "\n");
}

}  // namespace gambench::host
