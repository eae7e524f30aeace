#include "report/row_comparison.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <tuple>

#include "report/recorded_episodes.hpp"
#include "report/result_tables.hpp"
#include "report/statistics.hpp"

namespace gambench::host {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// Training seed, task, shift, noise seed, grid index.
using EpisodeKey = std::tuple<std::int64_t, std::string, std::string, std::uint64_t, std::uint64_t>;

std::string label_of_row(const json& experiment, const std::string& id, const fs::path& dir) {
  std::string known;
  for (const auto& row : experiment.at("rows")) {
    if (row.at("id") == id) return row.value("label", id);
    known += (known.empty() ? "" : ", ") + row.at("id").get<std::string>();
  }
  throw std::invalid_argument(dir.string() + ": no row '" + id + "'; its rows are " + known);
}

template <typename Key>
PairedCounts& counts_for(std::vector<std::pair<Key, PairedCounts>>& list, const Key& key) {
  const auto found = std::find_if(list.begin(), list.end(), [&](const auto& entry) { return entry.first == key; });
  if (found != list.end()) return found->second;
  return list.emplace_back(key, PairedCounts{}).second;
}

std::string rate_text(std::int64_t solved, std::int64_t n) {
  return std::to_string(solved) + " (" + format_fixed(100.0 * static_cast<double>(solved) / static_cast<double>(n), 1) +
         "%)";
}

std::vector<std::string> counts_line(const std::string& name, const PairedCounts& c) {
  return {name,
          std::to_string(c.pairs),
          rate_text(c.first_solved, c.pairs),
          rate_text(c.second_solved, c.pairs),
          std::to_string(c.only_first),
          std::to_string(c.only_second),
          format_p_value(c.mcnemar_p())};
}

}  // namespace

void PairedCounts::add(bool first, bool second) {
  ++pairs;
  first_solved += first;
  second_solved += second;
  only_first += first && !second;
  only_second += second && !first;
}

double PairedCounts::mcnemar_p() const { return mcnemar_exact_p(only_first, only_second); }

RowComparison compare_recorded_rows(const fs::path& experiment_dir, const std::string& first,
                                    const std::string& second) {
  const json experiment = read_json_file(experiment_dir / "experiment.json");
  RowComparison out;
  out.first = first;
  out.second = second;
  out.first_label = label_of_row(experiment, first, experiment_dir);
  out.second_label = label_of_row(experiment, second, experiment_dir);
  if (first == second) {
    throw std::invalid_argument(experiment_dir.string() + ": compares row '" + first + "' with itself");
  }
  std::map<EpisodeKey, bool> first_success, second_success;
  for_each_recorded_episode(episodes_file_of(experiment_dir), [&](const RecordedEpisode& e) {
    if (e.variant != first && e.variant != second) return;
    (e.variant == first ? first_success : second_success)[{e.training_seed, e.task, e.shift, e.noise_seed, e.index}] =
        e.success;
  });
  for (const auto& [key, solved] : first_success) {
    const auto other = second_success.find(key);
    if (other == second_success.end()) continue;
    const auto& [seed, task, shift, noise_seed, index] = key;
    counts_for(out.by_task, shift == "none" ? task : task + " (" + shift + ")").add(solved, other->second);
    counts_for(out.by_training_seed, seed).add(solved, other->second);
    out.all.add(solved, other->second);
  }
  if (out.all.pairs == 0) {
    throw std::invalid_argument(experiment_dir.string() + ": rows '" + first + "' (" +
                                std::to_string(first_success.size()) + " episodes) and '" + second + "' (" +
                                std::to_string(second_success.size()) +
                                " episodes) have no recorded episode in common");
  }
  const auto by_key = [](const auto& a, const auto& b) { return a.first < b.first; };
  std::sort(out.by_task.begin(), out.by_task.end(), by_key);
  std::sort(out.by_training_seed.begin(), out.by_training_seed.end(), by_key);
  return out;
}

std::string render_row_comparison(const RowComparison& c, const std::string& experiment_name) {
  const std::vector<std::string> header = {"",      "pairs", c.first + " solved", c.second + " solved",
                                           "only " + c.first, "only " + c.second, "McNemar p"};
  TextTable tasks{header, {}};
  tasks.header[0] = "task";
  for (const auto& [task, counts] : c.by_task) tasks.rows.push_back(counts_line(task, counts));
  tasks.rows.push_back(counts_line("all tasks", c.all));
  TextTable seeds{header, {}};
  seeds.header[0] = "training seed";
  for (const auto& [seed, counts] : c.by_training_seed) seeds.rows.push_back(counts_line(std::to_string(seed), counts));
  return "# " + experiment_name + ": " + c.first + " against " + c.second + "\n\n" + c.first + ": " + c.first_label +
         ". " + c.second + ": " + c.second_label +
         ".\n\nEpisodes recorded in both rows (the same training seed, task, shift, noise seed and grid index); "
         "the exact two-sided McNemar p-value of the discordant pairs.\n\n" +
         render_markdown(tasks) + "\n" + render_markdown(seeds);
}

}  // namespace gambench::host
