#include "report/results_summary.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <tuple>
#include <vector>

#include <gambench/atomic_write.hpp>
#include "report/mode_tables.hpp"
#include "report/recorded_episodes.hpp"
#include "report/report.hpp"
#include "report/result_tables.hpp"
#include "report/row_comparison.hpp"
#include "report/statistics.hpp"

namespace gambench::host {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// The same episode in two rows: training seed, task, shift, noise seed, grid index.
using EpisodeKey = std::tuple<std::int64_t, std::string, std::string, std::uint64_t, std::uint64_t>;

struct RowEpisodes {
  std::map<EpisodeKey, bool> success;
  std::vector<GroupedOutcome> outcomes;  // strata: the table's columns
  RowModes modes;  // one column per stratum, where the tasks label modes
};

struct RecordedExperiment {
  std::string folder;
  json description;  // experiment.json
  std::map<std::string, RowEpisodes> rows;
  std::set<std::string> commits;
  bool any_dirty = false;
  std::size_t cells_found = 0;
};

RecordedExperiment read_experiment(const fs::path& dir) {
  RecordedExperiment e;
  e.folder = dir.filename().string();
  e.description = read_json_file(dir / "experiment.json");
  std::map<std::pair<std::string, std::string>, std::int64_t> strata;
  for_each_recorded_episode(episodes_file_of(dir), [&](const RecordedEpisode& episode) {
    const auto stratum =
        strata.emplace(std::make_pair(episode.task, episode.shift), static_cast<std::int64_t>(strata.size()))
            .first->second;
    RowEpisodes& row = e.rows[episode.variant];
    row.success[{episode.training_seed, episode.task, episode.shift, episode.noise_seed, episode.index}] =
        episode.success;
    row.outcomes.push_back({stratum, episode.training_seed, static_cast<std::int64_t>(episode.index), episode.success});
    add_mode_episode(episode.record, static_cast<std::size_t>(stratum), stratum, episode.training_seed, row.modes);
  });
  if (fs::exists(dir / "report.json")) {
    const json report = read_json_file(dir / "report.json");
    for (const auto& cell : report.at("data").value("cells", json::array())) {
      const json& context = cell.at("context");
      e.commits.insert(context.value("git_commit", "unknown").substr(0, 7));
      e.any_dirty = e.any_dirty || context.value("git_dirty", false);
      ++e.cells_found;
    }
  }
  return e;
}

double rate_of(const RowEpisodes& row) {
  std::int64_t solved = 0;
  for (const auto& [key, s] : row.success) solved += s;
  return row.success.empty() ? 0.0 : static_cast<double>(solved) / static_cast<double>(row.success.size());
}

// "46.9 [40.6, 53.6]": the rate and the seed bootstrap interval, in percent.
std::string rate_with_interval(const RowEpisodes& row) {
  const Interval i = grouped_bootstrap_interval(row.outcomes);
  return format_fixed(100.0 * rate_of(row), 1) + " [" + format_fixed(100.0 * i.low, 1) + ", " +
         format_fixed(100.0 * i.high, 1) + "]";
}

std::string list(const json& values) {
  std::string text;
  for (const auto& v : values) text += (text.empty() ? "" : ", ") + v.dump();
  return text;
}

std::string label_of(const json& description, const std::string& id) {
  for (const auto& row : description.at("rows")) {
    if (row.at("id") == id) return row.value("label", id);
  }
  return id;
}

struct ClaimResult {
  std::string line;  // the Markdown row
  ClaimVerdict verdict = ClaimVerdict::unresolved;
  bool measured = false;
};

// The row's episodes of the tasks of suite `suite_id`.
RowEpisodes restricted_to_suite(const RowEpisodes& row, const json& description, const std::string& suite_id) {
  std::set<std::string> tasks;
  for (const auto& suite : description.value("suites", json::array())) {
    if (suite.at("id") == suite_id) tasks = suite.at("tasks").get<std::set<std::string>>();
  }
  RowEpisodes out;
  std::map<std::string, std::int64_t> strata;
  for (const auto& [key, solved] : row.success) {
    const auto& [seed, task, shift, noise_seed, index] = key;
    if (!tasks.contains(task)) continue;
    out.success[key] = solved;
    const auto stratum = strata.emplace(task + "\n" + shift, static_cast<std::int64_t>(strata.size())).first->second;
    out.outcomes.push_back({stratum, seed, static_cast<std::int64_t>(index), solved});
  }
  return out;
}

// "better keeps its modes": agrees where the entropy's whole interval is above the
// bound, contradicts where it is all below.
ClaimResult judge_entropy_claim(const RecordedExperiment& e, const json& claim) {
  const std::string better = claim.at("better");
  const double bound = claim.at("entropy_above");
  ClaimResult result;
  const std::string head = "| " + claim.at("text").get<std::string>() + " | " + label_of(e.description, better);
  const std::string against = " | modes' entropy above " + format_fixed(bound, 2) + " | ";
  const auto b = e.rows.find(better);
  const ModeEntropy entropy = b == e.rows.end() ? ModeEntropy{} : mode_entropy(b->second.modes);
  if (!entropy.value || !entropy.interval) {
    result.line = head + against + "no successful episode with a mode | not measured |";
    return result;
  }
  result.measured = true;
  result.verdict = entropy.interval->low > bound    ? ClaimVerdict::agrees
                   : entropy.interval->high < bound ? ClaimVerdict::contradicts
                                                    : ClaimVerdict::unresolved;
  result.line = head + ": entropy " + format_fixed(*entropy.value, 2) + " [" + format_fixed(entropy.interval->low, 2) +
                ", " + format_fixed(entropy.interval->high, 2) + "] (" + std::to_string(entropy.successes) +
                " successes)" + against + "- | " +
                (result.verdict == ClaimVerdict::unresolved ? "not resolved (the interval spans the bound)"
                                                            : to_string(result.verdict)) +
                " |";
  return result;
}

// "better's lead over worse is larger than the second pair's": each configuration all
// four rows ran gives d = (better - worse) - (second better - second worse); the exact
// sign test on the episodes where d is not 0 decides, and the gaps' sign says which way.
ClaimResult judge_gap_claim(const RecordedExperiment& e, const json& claim) {
  const std::array<std::string, 4> ids{claim.at("better"), claim.at("worse"), claim.at("gap_shrinks_to").at(0),
                                       claim.at("gap_shrinks_to").at(1)};
  const std::string text = claim.at("text");
  const auto gap_label = [&](std::size_t first) {
    return label_of(e.description, ids[first]) + " - " + label_of(e.description, ids[first + 1]);
  };
  ClaimResult result;
  const std::string suite = claim.value("suite", "");
  std::array<const RowEpisodes*, 4> rows{};
  std::array<std::optional<RowEpisodes>, 4> in_suite;  // a claim on one suite: its episodes only
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const auto row = e.rows.find(ids[i]);
    if (row == e.rows.end()) {
      result.line = "| " + text + " | " + gap_label(0) + " | " + gap_label(2) + " | no episodes of " + ids[i] +
                    " | not measured |";
      return result;
    }
    rows[i] = &row->second;
    if (!suite.empty()) rows[i] = &in_suite[i].emplace(restricted_to_suite(row->second, e.description, suite));
  }
  std::array<std::int64_t, 4> solved{};
  std::int64_t shrank = 0, grew = 0, configurations = 0;
  for (const auto& [key, first] : rows[0]->success) {
    std::array<int, 4> s{first, 0, 0, 0};
    bool in_all = true;
    for (std::size_t i = 1; i < 4 && in_all; ++i) {
      const auto other = rows[i]->success.find(key);
      in_all = other != rows[i]->success.end();
      if (in_all) s[i] = other->second;
    }
    if (!in_all) continue;
    for (std::size_t i = 0; i < 4; ++i) solved[i] += s[i];
    const int d = (s[0] - s[1]) - (s[2] - s[3]);
    shrank += d > 0;
    grew += d < 0;
    ++configurations;
  }
  if (configurations == 0) {
    result.line = "| " + text + " | " + gap_label(0) + " | " + gap_label(2) + " | no configuration all four rows ran |"
                  " not measured |";
    return result;
  }
  const auto points = [&](std::size_t first) {
    return 100.0 * static_cast<double>(solved[first] - solved[first + 1]) / static_cast<double>(configurations);
  };
  const double p = mcnemar_exact_p(shrank, grew);
  result.measured = true;
  result.verdict = claim_verdict(points(0), points(2), p);
  result.line = "| " + text + " | " + gap_label(0) + ": " + format_fixed(points(0), 1) + " points | " + gap_label(2) +
                ": " + format_fixed(points(2), 1) + " points (" + std::to_string(configurations) +
                " configurations all four ran) | " + format_p_value(p) + " (sign test, " + std::to_string(shrank) + "/" +
                std::to_string(grew) + ") | " + to_string(result.verdict) + " |";
  return result;
}

ClaimResult judge_claim(const RecordedExperiment& e, const json& claim) {
  if (claim.contains("entropy_above")) return judge_entropy_claim(e, claim);
  if (!claim.value("gap_shrinks_to", json::array()).empty()) return judge_gap_claim(e, claim);
  const std::string better = claim.at("better"), worse = claim.at("worse");
  ClaimResult result;
  const auto b = e.rows.find(better), w = e.rows.find(worse);
  if (b == e.rows.end() || w == e.rows.end()) {
    result.line = "| " + claim.at("text").get<std::string>() + " | " + label_of(e.description, better) + " | " +
                  label_of(e.description, worse) + " | no episodes of " + (b == e.rows.end() ? better : worse) +
                  " | not measured |";
    return result;
  }
  // A claim on one suite is judged on a copy of each row's episodes in it.
  const std::string suite = claim.value("suite", "");
  std::optional<RowEpisodes> better_in_suite, worse_in_suite;
  if (!suite.empty()) {
    better_in_suite = restricted_to_suite(b->second, e.description, suite);
    worse_in_suite = restricted_to_suite(w->second, e.description, suite);
  }
  const RowEpisodes& better_row = better_in_suite ? *better_in_suite : b->second;
  const RowEpisodes& worse_row = worse_in_suite ? *worse_in_suite : w->second;
  PairedCounts paired;
  for (const auto& [key, solved] : better_row.success) {
    const auto other = worse_row.success.find(key);
    if (other != worse_row.success.end()) paired.add(solved, other->second);
  }
  if (paired.pairs == 0) {
    result.line = "| " + claim.at("text").get<std::string>() + " | " + label_of(e.description, better) + " | " +
                  label_of(e.description, worse) + " | no paired episodes" + (suite.empty() ? "" : " in " + suite) +
                  " | not measured |";
    return result;
  }
  const double p = paired.mcnemar_p();
  result.measured = true;
  result.verdict = claim_verdict(rate_of(better_row), rate_of(worse_row), p);
  result.line = "| " + claim.at("text").get<std::string>() + " | " + label_of(e.description, better) + ": " +
                rate_with_interval(better_row) + " | " + label_of(e.description, worse) + ": " +
                rate_with_interval(worse_row) + " | " + format_p_value(p) + " (" + std::to_string(paired.only_first) + "/" +
                std::to_string(paired.only_second) + ") | " + to_string(result.verdict) + " |";
  return result;
}

}  // namespace

ClaimVerdict claim_verdict(double better_rate, double worse_rate, double p) {
  if (p >= 0.05 || better_rate == worse_rate) return ClaimVerdict::unresolved;
  return better_rate > worse_rate ? ClaimVerdict::agrees : ClaimVerdict::contradicts;
}

const char* to_string(ClaimVerdict verdict) {
  switch (verdict) {
    case ClaimVerdict::agrees: return "agrees";
    case ClaimVerdict::contradicts: return "contradicts";
    case ClaimVerdict::unresolved: return "not resolved (p >= 0.05)";
  }
  return "?";
}

ResultsSummary write_results_summary(const fs::path& results_root, const std::string& command,
                                     const TableStatus& status_of) {
  if (!fs::is_directory(results_root)) throw std::runtime_error(results_root.string() + ": not a folder");
  std::vector<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(results_root)) {
    if (entry.is_directory() && fs::exists(entry.path() / "experiment.json") &&
        fs::exists(episodes_file_of(entry.path()))) {
      folders.push_back(entry.path());
    }
  }
  std::sort(folders.begin(), folders.end());
  if (folders.empty()) {
    throw std::runtime_error(results_root.string() +
                             ": no experiment results in it (no sub-folder with experiment.json and episodes.jsonl.gz; "
                             "'gambench run' writes them)");
  }

  std::vector<RecordedExperiment> experiments;
  for (const auto& folder : folders) experiments.push_back(read_experiment(folder));

  std::ostringstream md, sections;
  md << "# Results\n\n"
     << "Written by `" << command << "` from the recorded cells of each experiment; not edited by hand. "
     << "Rates are success in % over every episode of a row, with a 95% bootstrap interval over training seeds "
        "and grid configurations (see each `table.md` for the per-task tables, Wilson intervals and the method). "
        "A claim is tested by the exact McNemar test on the episodes both rows ran (in brackets: solved by the "
        "better row only / by the worse only); it agrees or contradicts only at p < 0.05. The status says whether "
        "a table is still what this build and its experiment file would compute: current, or stale (how many "
        "cells would be recomputed, and why), or incomplete. A stale table's figures describe older code.\n\n";
  TextTable overview;
  overview.header = {"experiment", "question", "size", "claims", "status"};
  for (std::size_t i = 0; i < experiments.size(); ++i) {
    const RecordedExperiment& e = experiments[i];
    const json& d = e.description;
    const std::string status = status_of(folders[i]);
    const bool smoke = d.value("smoke", false);
    const std::string title = d.value("title", "").empty() ? d.at("name").get<std::string>() : d.value("title", "");
    sections << "## " << e.folder << ": " << title << (smoke ? " — SMOKE RUN, not a result" : "") << "\n\n";
    if (!d.value("question", "").empty()) sections << "**Question.** " << d.value("question", "") << "\n\n";
    std::size_t episodes = 0;
    for (const auto& [id, row] : e.rows) episodes = std::max(episodes, row.success.size());
    auto count_of = [](std::size_t n, const std::string& noun) {
      return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
    };
    const std::string size = count_of(d.at("training_seeds").size(), "training seed") + " x " +
                             count_of(d.at("noise_seeds").size(), "noise seed") + ", up to " +
                             std::to_string(episodes) + " episodes per row";
    std::string commits;
    for (const auto& c : e.commits) commits += (commits.empty() ? "" : ", ") + c;
    sections << "**Size.** Training seeds [" << list(d.at("training_seeds")) << "], noise seeds ["
             << list(d.at("noise_seeds")) << "], " << d.at("demos_per_task") << " demonstrations per task"
             << (rows_set_their_demos(d) ? " unless a row sets its own count" : "") << ", "
             << episodes << " episodes per row at most; " << e.cells_found << "/" << d.at("cells").size()
             << " cells recorded, from commit " << (commits.empty() ? "unknown" : commits)
             << (e.any_dirty ? " (dirty: not a publishable result)" : "") << ".\n\n"
             << "**Status.** " << status << ".\n\n";
    TextTable rows;
    rows.header = {"Variant", "success, all tasks"};
    for (const auto& row : d.at("rows")) {
      const auto found = e.rows.find(row.at("id"));
      rows.rows.push_back({row.value("label", row.at("id").get<std::string>()),
                           found == e.rows.end() ? "missing" : rate_with_interval(found->second)});
    }
    sections << render_markdown(rows) << "\n";
    int agree = 0, contradict = 0, unresolved = 0;
    const json claims = d.value("claims", json::array());
    if (claims.empty()) {
      sections << "The experiment file states no claim of the paper.\n\n";
    } else {
      sections << "| claim | better | worse | McNemar p | verdict |\n| --- | --- | --- | ---: | --- |\n";
      for (const auto& claim : claims) {
        const ClaimResult result = judge_claim(e, claim);
        sections << result.line << "\n";
        if (!result.measured) continue;
        agree += result.verdict == ClaimVerdict::agrees;
        contradict += result.verdict == ClaimVerdict::contradicts;
        unresolved += result.verdict == ClaimVerdict::unresolved;
      }
      sections << "\n";
    }
    sections << "Full tables: [" << e.folder << "/table.md](" << e.folder << "/table.md).\n\n";
    overview.rows.push_back({"[" + e.folder + "](" + e.folder + "/table.md)" + (smoke ? " (smoke)" : ""),
                             d.value("question", ""), size,
                             claims.empty() ? "none stated"
                                            : std::to_string(agree) + " agree, " + std::to_string(contradict) +
                                                  " contradict, " + std::to_string(unresolved) + " not resolved",
                             status});
  }
  md << render_markdown(overview) << "\n" << sections.str();
  ResultsSummary summary{md.str(), static_cast<int>(experiments.size())};
  write_file_atomically(results_root / "README.md", summary.markdown);
  return summary;
}

}  // namespace gambench::host
