// Result tables as people and programs read them: Markdown, CSV, JSON.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "files/run_metadata.hpp"

namespace gambench::host {

// "90.0 [59.6, 98.2] (10)": success rate in percent, its Wilson 95% interval, trials.
std::string format_rate_cell(std::int64_t successes, std::int64_t trials);
// value with exactly `digits` decimals ("%.*f").
std::string format_fixed(double value, int digits);
// "0.012", or "1.9e-06" below 0.001: a p-value as the tables print it.
std::string format_p_value(double p);
// "12m05s": a duration for progress lines and footers.
std::string format_minutes(double seconds);

struct TextTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  // each as long as header
};

// A GitHub-flavoured Markdown table (cells with '|' are escaped).
std::string render_markdown(const TextTable& table);
// RFC 4180 CSV: fields with commas, quotes or newlines are quoted.
std::string render_csv(const TextTable& table);

// The bytes of the file at `path`; std::runtime_error naming the file if it cannot be
// read.
std::string read_file_bytes(const std::filesystem::path& path);

// The JSON document in `path`; std::runtime_error naming the file if it cannot be read
// or is not JSON.
nlohmann::json read_json_file(const std::filesystem::path& path);

// Writes {"context": ..., "data": ...} atomically.
void write_json_result(const std::filesystem::path& path, const RunContext& context, const nlohmann::json& data);

}  // namespace gambench::host
