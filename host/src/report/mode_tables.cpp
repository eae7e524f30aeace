#include "report/mode_tables.hpp"

#include <algorithm>
#include <map>
#include <numeric>

namespace gambench::host {
namespace {

const StratumStatistic kEntropy = [](const std::vector<std::int64_t>& counts) { return normalised_entropy(counts); };

std::vector<std::size_t> every_column(std::size_t n) {
  std::vector<std::size_t> columns(n);
  std::iota(columns.begin(), columns.end(), std::size_t{0});
  return columns;
}

std::string entropy_cell(const ModeEntropy& e) {
  if (!e.value) return "- (0)";
  std::string cell = format_fixed(*e.value, 2);
  if (e.interval) cell += " [" + format_fixed(e.interval->low, 2) + ", " + format_fixed(e.interval->high, 2) + "]";
  return cell + " (" + std::to_string(e.successes) + ")";
}

std::vector<std::string> header_row(const std::vector<std::string>& headers) {
  std::vector<std::string> header = {"Variant"};
  header.insert(header.end(), headers.begin(), headers.end());
  header.push_back("Average");
  return header;
}

}  // namespace

bool add_mode_episode(const nlohmann::json& episode, std::size_t column, std::int64_t stratum,
                      std::int64_t training_seed, RowModes& row) {
  const nlohmann::json diagnostics = episode.value("diagnostics", nlohmann::json::object());
  if (!diagnostics.contains("mode") || !diagnostics.contains("modes")) return false;
  const int modes = static_cast<int>(diagnostics.at("modes").get<double>());
  const int mode = static_cast<int>(diagnostics.at("mode").get<double>());
  row.modes = std::max(row.modes, modes);
  if (row.outcomes.size() <= column) {
    row.outcomes.resize(column + 1);
    row.switched.resize(column + 1, 0);
    row.recorded.resize(column + 1, 0);
  }
  const bool success = episode.at("success").get<bool>();
  row.outcomes[column].push_back({stratum, training_seed, episode.at("index").get<std::int64_t>(),
                                  success && mode >= 0 && mode < modes ? mode : -1});
  row.switched[column] += diagnostics.value("mode_switches", 0.0) > 0 ? 1 : 0;
  ++row.recorded[column];
  return true;
}

ModeEntropy mode_entropy(const RowModes& row, const std::vector<std::size_t>& columns) {
  ModeEntropy result;
  std::vector<LabelledOutcome> outcomes;
  std::map<std::int64_t, std::vector<std::int64_t>> counts;  // per stratum: successes per mode
  for (const std::size_t c : columns) {
    if (c >= row.outcomes.size()) continue;
    for (const auto& o : row.outcomes[c]) {
      outcomes.push_back(o);
      auto& stratum = counts[o.stratum];
      stratum.resize(static_cast<std::size_t>(row.modes), 0);
      if (o.label >= 0) ++stratum[static_cast<std::size_t>(o.label)], ++result.successes;
    }
  }
  if (outcomes.empty() || row.modes < 1) return result;
  double sum = 0;
  int defined = 0;
  for (const auto& [stratum, by_mode] : counts) {
    if (const auto h = normalised_entropy(by_mode)) sum += *h, ++defined;
  }
  if (defined > 0) result.value = sum / defined;
  result.interval = grouped_bootstrap(outcomes, row.modes, kEntropy);
  return result;
}

ModeEntropy mode_entropy(const RowModes& row) { return mode_entropy(row, every_column(row.outcomes.size())); }

TextTable mode_entropy_table(const std::vector<RowModes>& rows, const std::vector<std::string>& headers) {
  TextTable table;
  table.header = header_row(headers);
  for (const auto& row : rows) {
    std::vector<std::string> line = {row.label};
    for (std::size_t c = 0; c < headers.size(); ++c) line.push_back(entropy_cell(mode_entropy(row, {c})));
    line.push_back(entropy_cell(mode_entropy(row, every_column(headers.size()))));
    table.rows.push_back(std::move(line));
  }
  return table;
}

TextTable mode_switch_table(const std::vector<RowModes>& rows, const std::vector<std::string>& headers) {
  TextTable table;
  table.header = header_row(headers);
  for (const auto& row : rows) {
    std::vector<std::string> line = {row.label};
    std::int64_t switched = 0, recorded = 0;
    for (std::size_t c = 0; c < headers.size(); ++c) {
      const std::int64_t s = c < row.switched.size() ? row.switched[c] : 0;
      const std::int64_t n = c < row.recorded.size() ? row.recorded[c] : 0;
      line.push_back(n > 0 ? format_rate_cell(s, n) : "-");
      switched += s, recorded += n;
    }
    line.push_back(recorded > 0 ? format_rate_cell(switched, recorded) : "-");
    table.rows.push_back(std::move(line));
  }
  return table;
}

}  // namespace gambench::host
