#include "report/report.hpp"

#include <algorithm>
#include <array>
#include <iterator>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include <gambench/atomic_write.hpp>
#include "evaluation/rollout.hpp"
#include "files/run_metadata.hpp"
#include "report/cell_name.hpp"
#include "report/failure_tables.hpp"
#include "report/mode_tables.hpp"
#include "report/recorded_episodes.hpp"
#include "report/result_tables.hpp"
#include "report/row_comparison.hpp"
#include "report/statistics.hpp"

namespace gambench::host {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// A column of the tables: one task (or, in an experiment with suites, one suite's
// tasks) under one shift.
struct Column {
  std::string name, shift, header;  // name: the task, or the suite id
};

// The same episode in two rows: training seed, stratum (task and shift), noise seed and
// grid index.
using EpisodeKey = std::tuple<std::int64_t, std::size_t, std::uint64_t, std::uint64_t>;

// Training metrics of a policy on its held-out demos (and on its training samples,
// for comparison), shown per row as the mean over its cells; a length in metres is
// shown in cm.
struct HeldOutMetric {
  const char* name;
  const char* header;
  double scale;
  int decimals;
};
constexpr HeldOutMetric kHeldOutMetrics[] = {
    {"heldout_position_error", "action position error, cm", 100.0, 1},
    {"heldout_token_accuracy", "token accuracy", 1.0, 3},
    {"token_accuracy_greedy", "token accuracy, training samples", 1.0, 3},
    {"heldout_object_position_error", "object probe error, cm", 100.0, 1},
};
constexpr std::size_t kHeldOutMetricCount = std::size(kHeldOutMetrics);

struct Row {
  std::string id, label;
  std::vector<double> paper;  // the paper's rate per column; empty for none
  std::string reference;  // the row it is tested against; empty for none
  std::vector<OutcomeTally> counts;  // per column
  std::map<EpisodeKey, bool> success;
  double train_seconds = 0, eval_seconds = 0;
  int cells = 0;
  // Per kHeldOutMetrics entry: the sum over the cells that report it, and how many do.
  std::array<std::pair<double, int>, kHeldOutMetricCount> held_out{};
  RowModes modes;  // where the tasks label each episode's behaviour mode
  RowFailures failures;  // where the tasks record each episode's furthest phase
};

// The held-out metrics table; no rows where no cell reports any of them.
TextTable held_out_table(const std::vector<Row>& rows) {
  TextTable table;
  table.header = {"Variant", "cells"};
  for (const auto& metric : kHeldOutMetrics) table.header.push_back(metric.header);
  for (const auto& row : rows) {
    if (std::none_of(row.held_out.begin(), row.held_out.end(), [](const auto& m) { return m.second > 0; })) continue;
    std::vector<std::string> line{row.label, std::to_string(row.cells)};
    for (std::size_t i = 0; i < kHeldOutMetricCount; ++i) {
      const auto& [sum, cells] = row.held_out[i];
      line.push_back(cells ? format_fixed(kHeldOutMetrics[i].scale * sum / cells, kHeldOutMetrics[i].decimals) : "-");
    }
    table.rows.push_back(line);
  }
  return table;
}

// Success (or grasp) table: the best row of a column is bold only where its Wilson
// interval lies wholly above the runner-up's.
TextTable rate_table(const std::vector<Row>& rows, const std::vector<Column>& columns,
                     std::int64_t OutcomeTally::*measure) {
  TextTable table;
  table.header.push_back("Variant");
  for (const auto& c : columns) table.header.push_back(c.header);
  table.header.push_back("Average");
  const std::size_t width = columns.size() + 1;
  std::vector<std::vector<OutcomeTally>> cells(rows.size(), std::vector<OutcomeTally>(width));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      cells[r][c] = rows[r].counts[c];
      cells[r][columns.size()] += rows[r].counts[c];
    }
  }
  std::vector<std::vector<bool>> bold(rows.size(), std::vector<bool>(width, false));
  for (std::size_t c = 0; c < width; ++c) {
    std::vector<std::pair<double, std::size_t>> order;
    for (std::size_t r = 0; r < rows.size(); ++r) {
      if (cells[r][c].n > 0) order.emplace_back(static_cast<double>(cells[r][c].*measure) / cells[r][c].n, r);
    }
    std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    if (order.size() >= 2) {
      const OutcomeTally& best = cells[order[0].second][c];
      const OutcomeTally& next = cells[order[1].second][c];
      bold[order[0].second][c] = wilson_interval(best.*measure, best.n).low > wilson_interval(next.*measure, next.n).high;
    }
  }
  for (std::size_t r = 0; r < rows.size(); ++r) {
    std::vector<std::string> line{rows[r].label};
    for (std::size_t c = 0; c < width; ++c) {
      const OutcomeTally& k = cells[r][c];
      const std::string text = k.n > 0 ? format_rate_cell(k.*measure, k.n) : "missing";
      line.push_back(bold[r][c] ? "**" + text + "**" : text);
    }
    table.rows.push_back(line);
  }
  return table;
}

// The column of each stratum (a task under a shift).
using ColumnOfStratum = std::vector<std::size_t>;

// The outcomes of `row` in `columns` (every column when empty), for the bootstrap,
// grouped by stratum.
std::vector<GroupedOutcome> grouped_outcomes(const Row& row, const ColumnOfStratum& column_of,
                                             const std::vector<std::size_t>& columns) {
  std::vector<GroupedOutcome> out;
  for (const auto& [key, solved] : row.success) {
    const auto [seed, stratum, noise_seed, index] = key;
    if (!columns.empty() && std::find(columns.begin(), columns.end(), column_of[stratum]) == columns.end()) continue;
    out.push_back({static_cast<std::int64_t>(stratum), seed, static_cast<std::int64_t>(index), solved});
  }
  return out;
}

struct SeedSpread {
  std::string per_seed;  // "41.7 / 35.4 / 50.0", in training-seed order
  Interval bootstrap;
  json record;
};

SeedSpread seed_spread(const Row& row, const ColumnOfStratum& column_of, const std::vector<std::size_t>& columns) {
  SeedSpread spread;
  const auto outcomes = grouped_outcomes(row, column_of, columns);
  if (outcomes.empty()) return spread;
  std::map<std::int64_t, std::pair<std::int64_t, std::int64_t>> by_seed;  // successes, episodes
  for (const auto& o : outcomes) {
    by_seed[o.training_seed].first += o.success;
    ++by_seed[o.training_seed].second;
  }
  spread.record = {{"by_training_seed", json::array()}};
  for (const auto& [seed, counts] : by_seed) {
    spread.per_seed += (spread.per_seed.empty() ? "" : " / ") +
                       format_fixed(100.0 * static_cast<double>(counts.first) / static_cast<double>(counts.second), 1);
    spread.record["by_training_seed"].push_back({{"training_seed", seed}, {"success", counts.first}, {"n", counts.second}});
  }
  spread.bootstrap = grouped_bootstrap_interval(outcomes);
  spread.record["bootstrap"] = {{"low", spread.bootstrap.low}, {"high", spread.bootstrap.high}};
  return spread;
}

// Every row's spread per column, then over all columns (the Average), computed once:
// each is a 2,000-replicate bootstrap, and the Markdown, CSV and JSON all show them.
std::vector<std::vector<SeedSpread>> seed_spreads(const std::vector<Row>& rows, const ColumnOfStratum& column_of,
                                                  std::size_t columns) {
  std::vector<std::vector<SeedSpread>> out(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < columns; ++c) out[r].push_back(seed_spread(rows[r], column_of, {c}));
    out[r].push_back(seed_spread(rows[r], column_of, {}));
  }
  return out;
}

// Our success beside the paper's, per column and averaged, for the rows that give the
// paper's numbers; no rows where none does.
TextTable paper_table(const std::vector<Row>& rows, const std::vector<Column>& columns) {
  TextTable table;
  table.header.push_back("Variant");
  for (const auto& c : columns) table.header.push_back(c.header);
  table.header.push_back("Average");
  for (const auto& row : rows) {
    if (row.paper.size() != columns.size()) continue;
    std::vector<std::string> line{row.label};
    OutcomeTally all;
    double paper_sum = 0;
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const OutcomeTally& k = row.counts[c];
      all += k;
      paper_sum += row.paper[c];
      line.push_back((k.n ? format_fixed(100.0 * k.success / k.n, 1) : "missing") + " / " + format_fixed(row.paper[c], 1));
    }
    line.push_back((all.n ? format_fixed(100.0 * all.success / all.n, 1) : "missing") + " / " +
                   format_fixed(paper_sum / static_cast<double>(columns.size()), 1));
    table.rows.push_back(line);
  }
  return table;
}

// The table's columns: each task (or suite) under each shift; and each stratum's
// (task and shift's) column, strata numbered in column order.
struct ColumnLayout {
  std::vector<Column> columns;
  std::vector<std::pair<std::string, std::string>> strata;  // task, shift
  ColumnOfStratum column_of;
};

ColumnLayout column_layout(const json& experiment) {
  const std::vector<std::string> shifts = experiment.at("shifts");
  const bool nominal_only = shifts.size() == 1 && shifts[0] == "none";
  struct Group {
    std::string name, label;
    std::vector<std::string> tasks;
  };
  std::vector<Group> groups;
  for (const auto& suite : experiment.value("suites", json::array())) {
    groups.push_back({suite.at("id"), suite.at("label"), suite.at("tasks").get<std::vector<std::string>>()});
  }
  if (groups.empty()) {
    for (const std::string task : experiment.at("tasks")) groups.push_back({task, task, {task}});
  }
  ColumnLayout layout;
  for (const auto& [name, label, tasks] : groups) {
    for (const auto& shift : shifts) {
      layout.columns.push_back(
          {name, shift, nominal_only ? label : label + " (" + (shift == "none" ? "nominal" : shift) + ")"});
      for (const auto& task : tasks) {
        layout.strata.emplace_back(task, shift);
        layout.column_of.push_back(layout.columns.size() - 1);
      }
    }
  }
  return layout;
}

// Each row's success per training seed and the bootstrap interval over seeds and
// configurations, per column and averaged over columns.
TextTable seed_table(const std::vector<Row>& rows, const std::vector<Column>& columns,
                     const std::vector<std::vector<SeedSpread>>& spreads) {
  TextTable table;
  table.header.push_back("Variant");
  for (const auto& c : columns) table.header.push_back(c.header);
  table.header.push_back("Average");
  for (std::size_t r = 0; r < rows.size(); ++r) {
    std::vector<std::string> line{rows[r].label};
    for (const SeedSpread& spread : spreads[r]) {
      line.push_back(spread.per_seed.empty() ? "missing"
                                             : spread.per_seed + " [" + format_fixed(100.0 * spread.bootstrap.low, 1) +
                                                   ", " + format_fixed(100.0 * spread.bootstrap.high, 1) + "]");
    }
    table.rows.push_back(line);
  }
  return table;
}

// The rows in the experiment's order, each with its reference (results recorded
// before rows named their own compare with the experiment's).
struct RowSet {
  std::vector<Row> rows;
  std::map<std::string, std::size_t> index;  // by variant id
  Row& of(const std::string& id) { return rows.at(index.at(id)); }
  const Row& of(const std::string& id) const { return rows.at(index.at(id)); }
};

RowSet rows_of(const json& experiment, std::size_t columns) {
  RowSet set;
  const std::string default_reference = experiment.at("reference");
  for (const auto& r : experiment.at("rows")) {
    const std::string id = r.at("id");
    set.index[id] = set.rows.size();
    const std::string reference = r.contains("reference") ? r.at("reference").get<std::string>()
                                  : id == default_reference ? ""
                                                            : default_reference;
    set.rows.push_back({id, r.at("label"), r.value("paper", std::vector<double>{}), reference,
                        std::vector<OutcomeTally>(columns), {}, 0, 0, 0, {}, {}, {}});
  }
  return set;
}

// What the cells' files add up to, beside the rows' tallies.
struct CellsRead {
  std::string episodes_text;  // episodes.jsonl.gz, uncompressed
  std::vector<std::string> missing;
  std::set<std::pair<std::string, bool>> commits;  // where the cells were computed, and whether dirty
  json summaries = json::array();
  std::size_t expected = 0, found = 0;
};

std::size_t stratum_of(const ColumnLayout& layout, const std::string& task, const std::string& shift,
                       const fs::path& experiment_file) {
  for (std::size_t s = 0; s < layout.strata.size(); ++s) {
    if (layout.strata[s].first == task && layout.strata[s].second == shift) return s;
  }
  throw std::runtime_error("episode of task '" + task + "' under shift '" + shift + "' is not in a column of " +
                           experiment_file.string());
}

// One cell's timing, held-out metrics and episodes into its row.
void add_cell(const json& cell, const json& result, const ColumnLayout& layout, const fs::path& experiment_file,
              const std::string& name, Row& row, CellsRead& read) {
  const json& data = result.at("data");
  const json& context = result.at("context");
  read.commits.insert({context.value("git_commit", "unknown").substr(0, 7), context.value("git_dirty", false)});
  const std::int64_t seed = cell.at("training_seed");
  ++row.cells;
  row.train_seconds += data.at("train").value("train_wall_seconds", 0.0);
  row.eval_seconds += data.value("evaluation_seconds", 0.0);
  const json metrics = data.at("train").value("metrics", json::object());
  for (std::size_t i = 0; i < kHeldOutMetricCount; ++i) {
    if (!metrics.contains(kHeldOutMetrics[i].name)) continue;
    row.held_out[i].first += metrics.at(kHeldOutMetrics[i].name).get<double>();
    ++row.held_out[i].second;
  }
  read.summaries.push_back({{"cell", name}, {"file", cell.at("file")}, {"train", data.at("train")},
                            {"evaluation_seconds", data.value("evaluation_seconds", 0.0)}, {"context", context}});
  for (const auto& episode : data.at("episodes")) {
    const std::size_t stratum = stratum_of(layout, episode.at("task"), episode.at("shift"), experiment_file);
    row.counts[layout.column_of[stratum]].add(episode.at("success").get<bool>(), episode.at("grasped").get<bool>(),
                                              episode.at("success_strict").get<bool>());
    row.success[{seed, stratum, episode.at("seed").get<std::uint64_t>(), episode.at("index").get<std::uint64_t>()}] =
        episode.at("success").get<bool>();
    add_mode_episode(episode, layout.column_of[stratum], static_cast<std::int64_t>(stratum), seed, row.modes);
    add_failure_episode(episode, row.failures);
    json line = episode;
    line["variant"] = row.id;
    line["training_seed"] = seed;
    line["cell_key"] = cell.at("cell_key");
    read.episodes_text += line.dump() + "\n";
  }
}

CellsRead read_cells(const fs::path& results_dir, const json& experiment, const ColumnLayout& layout, RowSet& rows) {
  CellsRead read;
  for (const auto& cell : experiment.at("cells")) {
    ++read.expected;
    const fs::path file = results_dir / cell.at("file").get<std::string>();
    const std::string name =
        cell_name(cell.at("variant"), cell.value("suite", ""), cell.at("training_seed").get<std::int64_t>());
    if (!fs::exists(file)) {
      read.missing.push_back(name);
      continue;
    }
    ++read.found;
    add_cell(cell, read_json_file(file), layout, results_dir / "experiment.json", name, rows.of(cell.at("variant")),
             read);
  }
  return read;
}

// Paired exact McNemar of each row against its reference, per column: the table, and
// each p-value with its counts (null where a row has no reference).
struct McNemarResults {
  TextTable table;
  std::vector<std::vector<json>> p_values;  // [row][column]
};

// The pairs of `row` (first) and `reference` (second) in column c.
PairedCounts pair_counts(const Row& row, const Row& reference, const ColumnOfStratum& column_of, std::size_t c) {
  PairedCounts counts;
  for (const auto& [key, solved] : row.success) {
    if (column_of[std::get<1>(key)] != c) continue;
    const auto other = reference.success.find(key);
    if (other != reference.success.end()) counts.add(solved, other->second);
  }
  return counts;
}

McNemarResults mcnemar_results(const RowSet& set, const ColumnLayout& layout) {
  const auto& columns = layout.columns;
  McNemarResults out;
  out.table.header = {"Variant", "against"};
  for (const auto& c : columns) out.table.header.push_back(c.header);
  out.p_values.assign(set.rows.size(), std::vector<json>(columns.size()));
  for (std::size_t r = 0; r < set.rows.size(); ++r) {
    const Row& row = set.rows[r];
    if (row.reference.empty()) continue;
    const Row& ref = set.of(row.reference);
    std::vector<std::string> line{row.label, ref.label};
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const PairedCounts counts = pair_counts(row, ref, layout.column_of, c);
      if (counts.pairs == 0) {
        line.push_back("no pairs");
        continue;
      }
      const double p = counts.mcnemar_p();
      out.p_values[r][c] = {{"p", p},
                            {"reference", ref.id},
                            {"only_row", counts.only_first},
                            {"only_reference", counts.only_second},
                            {"pairs", counts.pairs}};
      line.push_back(format_p_value(p) + " (" + std::to_string(counts.only_first) + "/" +
                     std::to_string(counts.only_second) + ")");
    }
    out.table.rows.push_back(line);
  }
  return out;
}

TextTable timing_table(const std::vector<Row>& rows) {
  TextTable timing;
  timing.header = {"Variant", "cells", "train wall s (mean)", "eval wall s (mean)"};
  for (const auto& row : rows) {
    timing.rows.push_back({row.label, std::to_string(row.cells),
                           row.cells ? format_fixed(row.train_seconds / row.cells, 0) : "-",
                           row.cells ? format_fixed(row.eval_seconds / row.cells, 0) : "-"});
  }
  return timing;
}

// Everything the Markdown report is drawn from.
struct ReportParts {
  const json& experiment;
  const RowSet& rows;
  const std::vector<Column>& columns;
  const std::vector<std::vector<SeedSpread>>& spreads;
  const McNemarResults& mcnemar;
  const CellsRead& cells;
};

void write_title_and_rates(std::ostream& md, const ReportParts& parts) {
  const json& experiment = parts.experiment;
  const bool smoke = experiment.at("smoke");
  md << "# " << (experiment.value("title", "").empty() ? experiment.at("name").get<std::string>() : experiment.value("title", ""))
     << (smoke ? " — SMOKE RUN" : "") << "\n\n";
  if (smoke) {
    md << "**Smoke run**: reduced demonstrations, steps and seeds to check the pipeline end to end. "
          "These numbers are not results.\n\n";
  }
  auto list = [](const json& values) {
    std::string text;
    for (const auto& v : values) text += (text.empty() ? "" : ", ") + v.dump();
    return text;
  };
  md << "Success rate in % with its Wilson 95% interval and the number of episodes, pooled over training seeds ["
     << list(experiment.at("training_seeds")) << "]; each task runs its 24-configuration grid once per noise seed ["
     << list(experiment.at("noise_seeds")) << "]. Policies observe `" << experiment.value("observation", "state")
     << "`; trained on " << experiment.at("demos_per_task") << " expert demonstrations per task"
     << (rows_set_their_demos(experiment) ? " unless a row sets its own count, which its label names" : "") << ". "
     << "Bold: best in its column, where its interval does not overlap the runner-up's.\n\n";
  md << render_markdown(rate_table(parts.rows.rows, parts.columns, &OutcomeTally::success)) << "\n";
  md << "## Success by training seed\n\n"
     << "Success in % of each training seed, in seed order, and in brackets a 95% bootstrap interval that resamples "
        "training seeds and grid configurations (each with replacement, within each task; the Average weighs tasks "
        "equally). The Wilson intervals above treat every episode as independent, but the episodes of one "
        "configuration under different noise seeds are correlated and training seeds differ, so those intervals "
        "are too narrow; this one accounts for both. With one training seed it resamples configurations only.\n\n"
     << render_markdown(seed_table(parts.rows.rows, parts.columns, parts.spreads)) << "\n";
  const TextTable against_paper = paper_table(parts.rows.rows, parts.columns);
  if (!against_paper.rows.empty()) {
    md << "## Against the paper\n\n"
       << "Our success in % / the paper's, per column; the Average is ours over every episode and the paper's "
          "mean over its columns. The paper's numbers come from its own robot, scenes, data and model.\n\n"
       << render_markdown(against_paper) << "\n";
  }
}

// Only where the tasks label each episode's mode (the mode tasks).
void write_mode_tables(std::ostream& md, const ReportParts& parts) {
  std::vector<RowModes> rows;
  bool any = false;
  for (const auto& row : parts.rows.rows) {
    rows.push_back(row.modes);
    rows.back().label = row.label;
    any = any || !row.modes.outcomes.empty();
  }
  if (!any) return;
  std::vector<std::string> headers;
  for (const auto& column : parts.columns) headers.push_back(column.header);
  md << "## Behaviour modes\n\n"
     << "The normalised entropy of the modes of the successful episodes (each episode's mode as the arm did it: the "
        "side it passed the post, the faces it grasped, the object it took first): 0 when a row's successes all "
        "take one mode, 1 when they take every mode equally. In brackets a 95% bootstrap interval over training "
        "seeds and grid configurations (as for success), then the number of successful episodes; the Average "
        "weighs tasks equally. A row that succeeds by one mode only has not resolved the averaging: it has "
        "dropped a mode.\n\n"
     << render_markdown(mode_entropy_table(rows, headers)) << "\n"
     << "Share of episodes, in %, that switched mode midway (a side changed while passing the post, a regrasp of "
        "the other faces, a block left out to take the other): a policy that does not commit.\n\n"
     << render_markdown(mode_switch_table(rows, headers)) << "\n";
}

// Only where the tasks record how far each episode got (the tabletop tasks).
void write_failure_tables(std::ostream& md, const ReportParts& parts) {
  std::vector<RowFailures> rows;
  for (const auto& row : parts.rows.rows) {
    rows.push_back(row.failures);
    rows.back().label = row.label;
  }
  if (std::all_of(rows.begin(), rows.end(), [](const RowFailures& r) { return r.recorded == 0; })) return;
  md << "## Where the failures were lost\n\n"
     << "Each row's failed episodes over every column, by the furthest phase they reached: never grasped the object "
        "(lost in the approach or the grasp), grasped it but never lifted it 3 cm, lifted it but never brought it "
        "over the target (lost in transport), over the target but the goal never held (lost in the place), and the "
        "goal held at some step but not at the end. In brackets the share of the row's failures.\n\n"
     << render_markdown(failure_phase_table(rows)) << "\n"
     << "The same failures by the task's reason at the last step.\n\n"
     << render_markdown(failure_reason_table(rows)) << "\n";
}

void write_other_measures(std::ostream& md, const ReportParts& parts) {
  const std::vector<Row>& rows = parts.rows.rows;
  md << "## Grasp rate\n\n" << render_markdown(rate_table(rows, parts.columns, &OutcomeTally::grasp)) << "\n";
  md << "## Strict success (released and resting on the target)\n\n"
     << render_markdown(rate_table(rows, parts.columns, &OutcomeTally::strict)) << "\n";
  md << "## Paired exact McNemar p-value against each row's reference\n\n"
     << "Each row against the row it differs from in the factor its label names (`gambench check` lists the "
        "keys). Same episodes (training seed, grid index, noise seed) in both rows; in brackets the discordant "
        "pairs (solved by this row only / by the reference only).\n\n"
     << render_markdown(parts.mcnemar.table) << "\n";
  const TextTable held_out = held_out_table(rows);
  if (!held_out.rows.empty()) {
    md << "## Held-out demos\n\n"
       << "Training metrics, the mean over a row's cells, on the demos held out of training: the policy run open "
          "loop (its executed positions against the demo's), GAM's greedy schema codes against the tokenizer's "
          "(beside the same on its training samples: a gap is memorising), and, for rows trained with "
          "`loss.object_probe`, the distance between the objects' positions the probe reads off the frames and the "
          "recorded ones. `-` where a row's policy reports none.\n\n"
       << render_markdown(held_out) << "\n";
  }
  write_mode_tables(md, parts);
  write_failure_tables(md, parts);
  md << "## Wall time\n\n" << render_markdown(timing_table(rows)) << "\n";
  if (!parts.cells.missing.empty()) {
    md << "**Missing cells** (not finished or failed; see the run's log):";
    for (const auto& m : parts.cells.missing) md << " " << m;
    md << "\n\n";
  }
}

// One line that starts with "Commit": everything on it changes from run to run.
void write_commit_line(std::ostream& md, const json& block, const std::string& command, const CellsRead& cells) {
  std::string computed_at;
  for (const auto& [commit, dirty] : cells.commits) {
    computed_at += (computed_at.empty() ? "`" : ", `") + commit + "`" + (dirty ? " (dirty)" : "");
  }
  md << "Commit `" << block.value("git_commit", "") << "`" << (block.value("git_dirty", false) ? " (dirty)" : "")
     << ", build `" << block.value("build_fingerprint", "") << "`. Generated by `" << command << "` at "
     << block.value("end_time", "") << " from " << cells.found << "/" << cells.expected << " cells"
     << (computed_at.empty() ? "" : ", computed at commit " + computed_at) << ".\n";
}

TextTable csv_table(const ReportParts& parts) {
  TextTable csv;
  csv.header = {"variant", "label",   "task",        "shift",       "n",      "success", "success_rate",
                "success_low", "success_high", "grasp", "grasp_rate", "strict", "mcnemar_reference", "mcnemar_p",
                "success_by_training_seed", "bootstrap_low", "bootstrap_high"};
  const std::vector<Row>& rows = parts.rows.rows;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < parts.columns.size(); ++c) {
      const OutcomeTally& k = rows[r].counts[c];
      const Interval w = wilson_interval(k.success, k.n);
      const SeedSpread& spread = parts.spreads[r][c];
      const json& p = parts.mcnemar.p_values[r][c];
      csv.rows.push_back({rows[r].id, rows[r].label, parts.columns[c].name, parts.columns[c].shift,
                          std::to_string(k.n), std::to_string(k.success),
                          k.n ? format_fixed(100.0 * k.success / k.n, 2) : "",
                          k.n ? format_fixed(100.0 * w.low, 2) : "", k.n ? format_fixed(100.0 * w.high, 2) : "",
                          std::to_string(k.grasp), k.n ? format_fixed(100.0 * k.grasp / k.n, 2) : "",
                          std::to_string(k.strict), rows[r].reference,
                          p.is_null() ? "" : format_fixed(p["p"].get<double>(), 6), spread.per_seed,
                          k.n ? format_fixed(100.0 * spread.bootstrap.low, 2) : "",
                          k.n ? format_fixed(100.0 * spread.bootstrap.high, 2) : ""});
    }
  }
  return csv;
}

json report_json(const ReportParts& parts, const json& block) {
  json counts = json::array();
  const std::vector<Row>& rows = parts.rows.rows;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < parts.columns.size(); ++c) {
      const OutcomeTally& k = rows[r].counts[c];
      counts.push_back({{"variant", rows[r].id}, {"task", parts.columns[c].name}, {"shift", parts.columns[c].shift},
                        {"n", k.n}, {"success", k.success}, {"grasp", k.grasp}, {"strict", k.strict},
                        {"mcnemar", parts.mcnemar.p_values[r][c]}, {"seeds", parts.spreads[r][c].record}});
    }
  }
  // Each row over every column, with the bootstrap the Average column shows.
  json averages = json::array();
  for (std::size_t r = 0; r < rows.size(); ++r) {
    OutcomeTally all;
    for (const OutcomeTally& k : rows[r].counts) all += k;
    averages.push_back({{"variant", rows[r].id}, {"n", all.n}, {"success", all.success},
                        {"seeds", parts.spreads[r][parts.columns.size()].record}});
  }
  return json{{"context", block},
              {"data", {{"experiment", parts.experiment}, {"counts", counts}, {"averages", averages},
                        {"missing_cells", parts.cells.missing}, {"cells", parts.cells.summaries}}}};
}

}  // namespace

bool rows_set_their_demos(const json& experiment) {
  const json& demos = experiment.at("demos_per_task");
  return std::any_of(experiment.at("rows").begin(), experiment.at("rows").end(), [&](const json& row) {
    const json data = row.value("data", json::object());
    return data.is_object() && data.contains("demos_per_task") && data.at("demos_per_task") != demos;
  });
}

ReportSummary write_report(const fs::path& results_dir, const std::string& command) {
  RunContext context;
  context.command = command;
  const json experiment = read_json_file(results_dir / "experiment.json");
  const ColumnLayout layout = column_layout(experiment);
  RowSet rows = rows_of(experiment, layout.columns.size());
  const CellsRead cells = read_cells(results_dir, experiment, layout, rows);
  const McNemarResults mcnemar = mcnemar_results(rows, layout);
  const auto spreads = seed_spreads(rows.rows, layout.column_of, layout.columns.size());
  const ReportParts parts{experiment, rows, layout.columns, spreads, mcnemar, cells};

  std::ostringstream md;
  write_title_and_rates(md, parts);
  write_other_measures(md, parts);
  context.end = std::chrono::system_clock::now();
  const json block = context_block(context);
  write_commit_line(md, block, command, cells);
  ReportSummary summary;
  summary.markdown = md.str();
  summary.cells_found = cells.found;
  summary.cells_expected = cells.expected;
  write_file_atomically(results_dir / "table.md", summary.markdown);
  write_file_atomically(results_dir / "table.csv", render_csv(csv_table(parts)));
  write_recorded_episodes(results_dir, cells.episodes_text);
  write_file_atomically(results_dir / "report.json", report_json(parts, block).dump(2) + "\n");
  return summary;
}

}  // namespace gambench::host
