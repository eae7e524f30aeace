#include "report/failure_tables.hpp"

#include <algorithm>
#include <numeric>


namespace gambench::host {
namespace {

constexpr std::array<const char*, kPhases> kLostAt = {
    "never grasped", "grasped, not lifted", "lifted, never over the target", "over the target, never placed",
    "placed, then lost"};

std::string count_and_share(std::int64_t count, std::int64_t of) {
  if (of == 0) return "-";
  return std::to_string(count) + " (" + format_fixed(100.0 * static_cast<double>(count) / static_cast<double>(of), 1) +
         "%)";
}

// The reasons in order of their count over every row (ties by name).
std::vector<std::string> reasons_by_count(const std::vector<RowFailures>& rows) {
  std::map<std::string, std::int64_t> total;
  for (const auto& row : rows) {
    for (const auto& [reason, count] : row.reasons) total[reason] += count;
  }
  std::vector<std::string> reasons;
  for (const auto& entry : total) reasons.push_back(entry.first);
  std::stable_sort(reasons.begin(), reasons.end(),
                   [&](const std::string& a, const std::string& b) { return total.at(a) > total.at(b); });
  return reasons;
}

}  // namespace

std::int64_t RowFailures::failed() const { return std::accumulate(failed_at.begin(), failed_at.end(), std::int64_t{0}); }

bool add_failure_episode(const nlohmann::json& episode, RowFailures& row) {
  const nlohmann::json diagnostics = episode.value("diagnostics", nlohmann::json::object());
  if (!diagnostics.contains("phase_reached")) return false;
  ++row.recorded;
  if (episode.at("success").get<bool>()) return true;
  const auto phase = std::clamp<std::int64_t>(static_cast<std::int64_t>(diagnostics.at("phase_reached").get<double>()),
                                              0, static_cast<std::int64_t>(kPhases) - 1);
  ++row.failed_at[static_cast<std::size_t>(phase)];
  const std::string error = episode.value("error", "");
  const std::string reason = !error.empty() ? "plugin error" : episode.value("failure_reason", "");
  ++row.reasons[reason.empty() ? "(none given)" : reason];
  return true;
}

TextTable failure_phase_table(const std::vector<RowFailures>& rows) {
  TextTable table;
  table.header = {"Variant", "failed"};
  for (const char* phase : kLostAt) table.header.push_back(phase);
  for (const auto& row : rows) {
    if (row.recorded == 0) continue;
    std::vector<std::string> line{row.label, std::to_string(row.failed()) + " of " + std::to_string(row.recorded)};
    for (const std::int64_t count : row.failed_at) line.push_back(count_and_share(count, row.failed()));
    table.rows.push_back(std::move(line));
  }
  return table;
}

TextTable failure_reason_table(const std::vector<RowFailures>& rows, std::size_t most) {
  std::vector<std::string> reasons = reasons_by_count(rows);
  const bool rest = reasons.size() > most;
  reasons.resize(std::min(most, reasons.size()));
  TextTable table;
  table.header = {"Variant", "failed"};
  table.header.insert(table.header.end(), reasons.begin(), reasons.end());
  if (rest) table.header.push_back("other reasons");
  for (const auto& row : rows) {
    if (row.recorded == 0) continue;
    std::vector<std::string> line{row.label, std::to_string(row.failed())};
    std::int64_t shown = 0;
    for (const auto& reason : reasons) {
      const auto found = row.reasons.find(reason);
      const std::int64_t count = found == row.reasons.end() ? 0 : found->second;
      shown += count;
      line.push_back(count_and_share(count, row.failed()));
    }
    if (rest) line.push_back(count_and_share(row.failed() - shown, row.failed()));
    table.rows.push_back(std::move(line));
  }
  return table;
}

}  // namespace gambench::host
