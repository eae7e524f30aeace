#include "config/experiment.hpp"

#include <algorithm>
#include <optional>
#include <set>

#include "config/config_loader.hpp"
#include "config/shift_name.hpp"
#include "config/suggest.hpp"

namespace gambench::host {
namespace {

ConfigSchema experiment_schema() {
  ConfigSchema schema;
  schema.add({"name", ValueKind::string, std::nullopt, {}, {}, {}, "experiment name, used for results/<name>/"});
  schema.string("title", "", "table caption");
  schema.string("question", "", "what the table asks, in one sentence (for the results summary)");
  schema.add({"tasks", ValueKind::string_list, ConfigValue{std::vector<std::string>{}}, {}, {}, {},
              "task plugins, the table's columns (or [[suite]] tables instead)"});
  schema.add({"reference", ValueKind::string, std::nullopt, {}, {}, {}, "variant id the other rows are tested against"});
  schema.choice("observation", "state", {"rgb", "state"}, "what policies observe");
  schema.add({"training_seeds", ValueKind::integer_list, ConfigValue{std::vector<std::int64_t>{0, 1, 2}}, 0.0, {}, {},
              "one cell per variant and training seed"});
  schema.add({"noise_seeds", ValueKind::integer_list, ConfigValue{std::vector<std::int64_t>{0, 1, 2}}, 0.0, {}, {},
              "evaluation repeats each task's grid once per noise seed"});
  schema.add({"shifts", ValueKind::string_list, ConfigValue{std::vector<std::string>{"none"}}, {}, {}, {},
              "evaluation shifts, kind[:magnitude]: none, visual, camera, dynamics"});
  return schema;
}

ConfigSchema data_schema() {
  ConfigSchema schema;
  schema.integer("demos_per_task", 50, 1.0, {}, "expert demonstrations collected per task");
  schema.integer("held_out_demos_per_task", 5, 0.0, {},
                 "further demonstrations per task, kept out of training; the training metrics report each policy's "
                 "open-loop error on them");
  schema.integer("seed", 1000, 0.0, {}, "seed of the demonstration episodes");
  schema.integer("image_size", 0, 0.0, 1024.0, "square frames recorded in the demos (needed for rgb)");
  schema.boolean("wrist_camera", false,
                 "also record the gripper camera's frames (eye_in_hand_rgb), for policies with encoder.wrist_camera");
  return schema;
}

ConfigSchema smoke_schema() {
  ConfigSchema schema;
  schema.add({"training_seeds", ValueKind::integer_list, ConfigValue{std::vector<std::int64_t>{0}}, 0.0, {}, {},
              "training seeds at --smoke"});
  schema.add({"noise_seeds", ValueKind::integer_list, ConfigValue{std::vector<std::int64_t>{0}}, 0.0, {}, {},
              "noise seeds at --smoke"});
  schema.integer("demos_per_task", 5, 1.0, {}, "demonstrations per task at --smoke");
  schema.integer("held_out_demos_per_task", 1, 0.0, {}, "held-out demonstrations per task at --smoke");
  schema.add({"set", ValueKind::string_list, ConfigValue{std::vector<std::string>{}}, {}, {}, {},
              "key=value overrides applied to every variant at --smoke"});
  schema.integer("tasks_per_suite", 0, 0.0, {}, "at --smoke, each [[suite]] keeps its first this many tasks (0: all)");
  return schema;
}

ConfigSchema variant_schema() {
  ConfigSchema schema;
  schema.add({"id", ValueKind::string, std::nullopt, {}, {}, {}, "row key"});
  schema.string("label", "", "row label (default: the id)");
  schema.add({"policy", ValueKind::string, std::nullopt, {}, {}, {}, "policy plugin name"});
  schema.string("reference", "",
                "variant id this row is tested against, so that it differs in one factor (default: [experiment] "
                "reference)");
  schema.add({"paper", ValueKind::real_list, ConfigValue{std::vector<double>{}}, 0.0, 100.0, {},
              "the paper's success rate (%) of this row, one per column, shown beside ours"});
  return schema;
}

ConfigSchema suite_schema() {
  ConfigSchema schema;
  schema.add({"id", ValueKind::string, std::nullopt, {}, {}, {}, "suite key, part of its cells' names"});
  schema.string("label", "", "column header (default: the id)");
  schema.add({"tasks", ValueKind::string_list, std::nullopt, {}, {}, {}, "task plugins one policy trains on together"});
  return schema;
}

ConfigSchema claim_schema() {
  ConfigSchema schema;
  schema.add({"text", ValueKind::string, std::nullopt, {}, {}, {}, "the paper's claim, in words"});
  schema.add({"better", ValueKind::string, std::nullopt, {}, {}, {}, "variant id the claim says solves more episodes"});
  schema.string("worse", "", "variant id it is compared with (or give entropy_above)");
  schema.real("entropy_above", 0.0, 0.0, 1.0,
              "instead of worse: the normalised entropy of better's successful episodes' modes exceeds this");
  schema.string("suite", "", "judge the claim on this [[suite]]'s episodes only (default: every column)");
  schema.add({"gap_shrinks_to", ValueKind::string_list, ConfigValue{std::vector<std::string>{}}, {}, {}, {},
              "[better, worse] of a second pair: better's lead over worse is larger than this pair's"});
  return schema;
}

ConfigSchema representation_schema() {
  ConfigSchema schema;
  schema.add({"variants", ValueKind::string_list, ConfigValue{std::vector<std::string>{}}, {}, {}, {},
              "variant ids whose checkpoints `gambench analyze` examines after the tables"});
  schema.integer("training_seed", -1, -1.0, {}, "the cells' training seed to analyse (-1: the first training seed)");
  schema.integer("noise_seeds", 1, 1.0, 100.0, "each task's grid repeated this many times");
  return schema;
}

ConfigSchema limits_schema() {
  const TimeLimits defaults;
  ConfigSchema schema;
  schema.real("call_seconds", defaults.call_seconds, 0.001, {}, "seconds one policy.act() (or other plugin call) may take");
  schema.real("episode_seconds", defaults.episode_seconds, 0.001, {}, "seconds one evaluation episode may take");
  schema.real("cell_seconds", defaults.cell_seconds, 0.001, {}, "seconds one cell (training and evaluation) may take");
  return schema;
}

ConfigSchema slurm_schema() {
  ConfigSchema schema;
  schema.string("partition", "", "sbatch --partition (empty: the cluster's default)");
  schema.string("time", "", "sbatch --time of each cell, e.g. \"02:00:00\" (empty: the partition's default)");
  schema.integer("cpus", 0, 0.0, 1024.0, "sbatch --cpus-per-task (0: the cluster's default)");
  schema.string("mem", "", "sbatch --mem, e.g. \"8G\" (empty: the cluster's default)");
  schema.add({"sbatch_args", ValueKind::string_list, ConfigValue{std::vector<std::string>{}}, {}, {}, {},
              "further sbatch arguments, e.g. [\"--account=lab\"]"});
  return schema;
}

const std::vector<std::string> kTopLevelKeys = {"experiment", "data",    "smoke", "limits",
                                                "slurm",      "variant", "claim", "representation", "suite"};

std::vector<std::string> names_of(const PluginRegistry& plugins, PluginKind kind) {
  std::vector<std::string> names;
  for (const auto& record : plugins.plugins()) {
    if (record.kind == kind) names.push_back(record.name);
  }
  return names;
}

std::string unknown_plugin(PluginKind kind, const std::string& name, const PluginRegistry& plugins) {
  const auto known = names_of(plugins, kind);
  std::string message = std::string("unknown ") + to_string(kind) + " plugin '" + name + "'";
  if (auto guess = nearest(name, known)) {
    message += " (did you mean '" + *guess + "'?)";
  } else if (known.empty()) {
    message += " (no " + std::string(to_string(kind)) + " plugin is loaded; see 'gambench plugins')";
  } else {
    message += " (loaded: ";
    for (std::size_t i = 0; i < known.size(); ++i) message += (i ? ", " : "") + known[i];
    message += ")";
  }
  return message;
}

// The sub-table `key` of root, or an empty table; a non-table is reported. A pointer
// into root, never a copy: toml++ does not copy source regions, and every diagnostic
// must cite file:line:column.
const toml::table& section(const toml::table& root, const std::string& key, std::vector<ConfigDiagnostic>& diagnostics) {
  static const toml::table empty;
  const toml::node* node = root.get(key);
  if (node == nullptr) return empty;
  if (!node->is_table()) {
    diagnostics.push_back({location_of(*node), "'" + key + "' must be a table ([" + key + "])"});
    return empty;
  }
  return *node->as_table();
}

// Each name of [experiment] tasks is a loaded task; read from the list itself, since
// experiment.tasks also holds the suites' tasks when a file wrongly gives both.
void check_task_names(const toml::node& list, const PluginRegistry& plugins, std::vector<ConfigDiagnostic>& diagnostics) {
  const toml::array* names = list.as_array();
  if (names == nullptr) return;  // its type is reported where the list is read
  for (const toml::node& name : *names) {
    const auto text = name.value<std::string>();
    if (text && plugins.find(PluginKind::task, *text) == nullptr) {
      diagnostics.push_back({location_of(name), unknown_plugin(PluginKind::task, *text, plugins)});
    }
  }
}

// The [[suite]] tables: ids unique, each task known and in one suite only.
std::vector<ExperimentSuite> read_suites(const toml::node& node, const PluginRegistry& plugins,
                                         std::vector<ConfigDiagnostic>& diagnostics) {
  const toml::array* tables = node.as_array();
  if (tables == nullptr || tables->empty() || !tables->is_array_of_tables()) {
    diagnostics.push_back({location_of(node), "expected one or more [[suite]] tables"});
    return {};
  }
  std::vector<ExperimentSuite> suites;
  std::set<std::string> ids, tasks;
  for (const toml::node& element : *tables) {
    const toml::table& table = *element.as_table();
    const Config fields = validate_table(table, suite_schema(), location_of(table), "[[suite]]", diagnostics);
    if (!fields.contains("id") || !fields.contains("tasks")) continue;
    ExperimentSuite suite{fields.string("id"), fields.string("label"), fields.string_list("tasks")};
    if (suite.label.empty()) suite.label = suite.id;
    if (!ids.insert(suite.id).second) {
      diagnostics.push_back({location_of(*table.get("id")), "duplicate suite id '" + suite.id + "'"});
    }
    if (suite.tasks.empty()) diagnostics.push_back({location_of(*table.get("tasks")), "suite '" + suite.id + "' lists no task"});
    check_task_names(*table.get("tasks"), plugins, diagnostics);
    for (std::size_t i = 0; i < suite.tasks.size(); ++i) {
      if (!tasks.insert(suite.tasks[i]).second) {
        diagnostics.push_back({location_of(*table.get("tasks")->as_array()->get(i)),
                               "task '" + suite.tasks[i] + "' is in more than one suite"});
      }
    }
    suites.push_back(std::move(suite));
  }
  return suites;
}

// Reads an experiment file step by step. Every step reports what it finds wrong and
// goes on, so one run names every problem; only a missing name, reference, column set
// or variant list stops the reading early.
class ExperimentReader final {
 public:
  ExperimentReader(const std::filesystem::path& path, const PluginRegistry& plugins, bool smoke,
                   const std::vector<std::string>& overrides)
      : root_(parse_toml_file(path)), file_location_(path.string() + ":1:1"), plugins_(plugins),
        overrides_(overrides) {
    experiment_.source = path;
    experiment_.smoke = smoke;
  }

  Experiment read() {
    check_top_level_keys();
    read_sections();
    read_columns();
    read_settings();
    apply_smoke_scale();
    check_columns_and_seeds();
    read_variants();
    check_smoke_keys_used();
    read_claims();
    read_representation();
    resolve_references();
    throw_if_any(std::move(diagnostics_));
    return std::move(experiment_);
  }

 private:
  Config validated(const std::string& key, const ConfigSchema& schema) {
    return validate_table(section(root_, key, diagnostics_), schema, file_location_, "[" + key + "]", diagnostics_);
  }

  void check_top_level_keys() {
    for (auto&& [key, node] : root_) {
      const std::string name(key.str());
      if (std::find(kTopLevelKeys.begin(), kTopLevelKeys.end(), name) != kTopLevelKeys.end()) continue;
      std::string message = "unknown top-level key '" + name + "'";
      if (auto guess = nearest(name, kTopLevelKeys)) message += " (did you mean '" + *guess + "'?)";
      diagnostics_.push_back({location_of(key.source()), message});
    }
  }

  // The plain sections; [limits] and [slurm] go straight into the experiment.
  void read_sections() {
    meta_ = validated("experiment", experiment_schema());
    data_ = validated("data", data_schema());
    smoke_config_ = validated("smoke", smoke_schema());
    const Config limits = validated("limits", limits_schema());
    if (limits.contains("call_seconds")) experiment_.limits.call_seconds = limits.real("call_seconds");
    if (limits.contains("episode_seconds")) experiment_.limits.episode_seconds = limits.real("episode_seconds");
    if (limits.contains("cell_seconds")) experiment_.limits.cell_seconds = limits.real("cell_seconds");
    const Config slurm = validated("slurm", slurm_schema());
    representation_ = validated("representation", representation_schema());
    SlurmSettings& settings = experiment_.slurm;
    if (slurm.contains("partition")) settings.partition = slurm.string("partition");
    if (slurm.contains("time")) settings.time = slurm.string("time");
    if (slurm.contains("cpus")) settings.cpus = slurm.integer("cpus");
    if (slurm.contains("mem")) settings.mem = slurm.string("mem");
    if (slurm.contains("sbatch_args")) settings.sbatch_args = slurm.string_list("sbatch_args");
  }

  // The columns: [experiment] tasks or [[suite]] tables, never both. Without a name,
  // a reference or columns nothing further can be checked, so the reading stops.
  void read_columns() {
    suites_node_ = root_.get("suite");
    tasks_node_ = root_.at_path("experiment.tasks").node();
    if (suites_node_ != nullptr) experiment_.suites = read_suites(*suites_node_, plugins_, diagnostics_);
    if (experiment_.smoke && smoke_config_.contains("tasks_per_suite") && smoke_config_.integer("tasks_per_suite") > 0) {
      const auto keep = static_cast<std::size_t>(smoke_config_.integer("tasks_per_suite"));
      for (auto& suite : experiment_.suites) suite.tasks.resize(std::min(keep, suite.tasks.size()));
    }
    if (suites_node_ != nullptr && tasks_node_ != nullptr) {
      diagnostics_.push_back({location_of(*tasks_node_), "give either [experiment] tasks or [[suite]] tables, not both"});
    }
    const bool no_columns = suites_node_ == nullptr && tasks_node_ == nullptr;
    if (no_columns) diagnostics_.push_back({file_location_, "[experiment] needs 'tasks' (or [[suite]] tables)"});
    if (!meta_.contains("name") || !meta_.contains("reference") || no_columns) throw_if_any(std::move(diagnostics_));
  }

  void read_settings() {
    Experiment& e = experiment_;
    e.name = meta_.string("name");
    e.title = meta_.string("title");
    e.question = meta_.string("question");
    if (tasks_node_ != nullptr && meta_.contains("tasks")) e.tasks = meta_.string_list("tasks");
    for (const auto& suite : e.suites) e.tasks.insert(e.tasks.end(), suite.tasks.begin(), suite.tasks.end());
    e.reference = meta_.string("reference");
    if (meta_.contains("observation")) e.observation = meta_.string("observation");
    if (meta_.contains("training_seeds")) e.training_seeds = meta_.integer_list("training_seeds");
    if (meta_.contains("noise_seeds")) e.noise_seeds = meta_.integer_list("noise_seeds");
    if (meta_.contains("shifts")) e.shifts = meta_.string_list("shifts");
    if (data_.contains("demos_per_task")) e.demos_per_task = e.written_demos_per_task = data_.integer("demos_per_task");
    if (data_.contains("held_out_demos_per_task")) e.held_out_demos_per_task = data_.integer("held_out_demos_per_task");
    if (data_.contains("seed")) e.data_seed = data_.integer("seed");
    if (data_.contains("image_size")) e.image_size = data_.integer("image_size");
    if (data_.contains("wrist_camera")) e.wrist_camera = data_.boolean("wrist_camera");
    check_shifts_and_frames();
  }

  void check_shifts_and_frames() {
    const Experiment& e = experiment_;
    for (std::size_t i = 0; i < e.shifts.size(); ++i) {
      try {
        parse_shift(e.shifts[i]);
      } catch (const std::invalid_argument& error) {
        diagnostics_.push_back({location_of(*root_.at_path("experiment.shifts").as_array()->get(i)), error.what()});
      }
    }
    if (meta_.contains("shifts") && e.shifts.empty()) {
      diagnostics_.push_back({file_location_, "'shifts' lists no shift (use [\"none\"])"});
    }
    if (e.observation == "rgb" && e.image_size == 0 && data_.contains("image_size")) {
      diagnostics_.push_back({file_location_, "rgb experiments need [data] image_size > 0 (frames to record)"});
    }
    if (e.wrist_camera && e.image_size == 0) {
      diagnostics_.push_back({file_location_, "[data] wrist_camera = true records frames at image_size, which is 0; "
                                              "set [data] image_size > 0"});
    }
  }

  void apply_smoke_scale() {
    if (!experiment_.smoke) return;
    Experiment& e = experiment_;
    if (smoke_config_.contains("training_seeds")) e.training_seeds = smoke_config_.integer_list("training_seeds");
    if (smoke_config_.contains("noise_seeds")) e.noise_seeds = smoke_config_.integer_list("noise_seeds");
    if (smoke_config_.contains("demos_per_task")) e.demos_per_task = smoke_config_.integer("demos_per_task");
    if (smoke_config_.contains("held_out_demos_per_task")) {
      e.held_out_demos_per_task = smoke_config_.integer("held_out_demos_per_task");
    }
  }

  void check_columns_and_seeds() {
    if (tasks_node_ != nullptr) {
      if (meta_.contains("tasks") && experiment_.tasks.empty()) {
        diagnostics_.push_back({location_of(*tasks_node_), "'tasks' lists no task"});
      }
      check_task_names(*tasks_node_, plugins_, diagnostics_);
    }
    if (meta_.contains("training_seeds") && experiment_.training_seeds.empty()) {
      diagnostics_.push_back({file_location_, "no training seed"});
    }
    if (meta_.contains("noise_seeds") && experiment_.noise_seeds.empty()) {
      diagnostics_.push_back({file_location_, "no noise seed"});
    }
  }

  void read_variants() {
    const toml::node* variants_node = root_.get("variant");
    const toml::array* variants = variants_node != nullptr ? variants_node->as_array() : nullptr;
    if (variants == nullptr || variants->empty() || !variants->is_array_of_tables()) {
      diagnostics_.push_back({variants_node != nullptr ? location_of(*variants_node) : file_location_,
                              "expected one or more [[variant]] tables"});
      throw_if_any(std::move(diagnostics_));
    }
    for (const toml::node& element : *variants) {
      if (auto variant = read_variant(*element.as_table())) experiment_.variants.push_back(std::move(*variant));
    }
  }

  // One [[variant]]: its fields, then its policy's config with the experiment's
  // observation, the [smoke] settings and the --set overrides applied in that order.
  std::optional<ExperimentVariant> read_variant(const toml::table& table) {
    const std::string where = location_of(table);
    const Config fields =
        validate_table(table, variant_schema(), where, "[[variant]]", diagnostics_, {}, {"config", "data", "evaluation"});
    if (!fields.contains("id") || !fields.contains("policy")) return std::nullopt;
    ExperimentVariant variant;
    variant.id = fields.string("id");
    variant.label = fields.string("label").empty() ? variant.id : fields.string("label");
    variant.policy = fields.string("policy");
    variant.reference = fields.string("reference");
    variant.paper = fields.real_list("paper");
    check_paper_rates(variant, table);
    if (!variant.reference.empty()) reference_nodes_.push_back({variant.id, variant.reference, table.get("reference")});
    if (!ids_.insert(variant.id).second) {
      diagnostics_.push_back({location_of(*table.get("id")), "duplicate variant id '" + variant.id + "'"});
    }
    const PluginRecord* record = plugins_.find(PluginKind::policy, variant.policy);
    if (record == nullptr) {
      diagnostics_.push_back(
          {location_of(*table.get("policy")), unknown_plugin(PluginKind::policy, variant.policy, plugins_)});
      return std::nullopt;
    }
    variant.config = variant_config(table, *record, "policy '" + variant.policy + "' (variant '" + variant.id + "')");
    if (const toml::node* data = table.get("data")) {
      variant.data = read_data_override(*data, "variant '" + variant.id + "'", diagnostics_);
    }
    if (const toml::node* evaluation = table.get("evaluation")) {
      variant.evaluation = read_row_evaluation(*evaluation, "variant '" + variant.id + "'", diagnostics_);
    }
    return variant;
  }

  void check_paper_rates(const ExperimentVariant& variant, const toml::table& table) {
    const Experiment& e = experiment_;
    const std::size_t columns = e.suites.empty() ? e.tasks.size() * e.shifts.size() : e.suites.size();
    if (variant.paper.empty() || variant.paper.size() == columns) return;
    diagnostics_.push_back({location_of(*table.get("paper")), "'paper' gives " + std::to_string(variant.paper.size()) +
                                                                  " rate(s); the table has " + std::to_string(columns) +
                                                                  " column(s)"});
  }

  Config variant_config(const toml::table& table, const PluginRecord& record, const std::string& subject) {
    static const toml::table no_config;
    const toml::table* config_table = &no_config;
    if (const toml::node* config_node = table.get("config")) {
      if (config_node->is_table()) {
        config_table = config_node->as_table();
      } else {
        diagnostics_.push_back({location_of(*config_node), "'config' must be a table"});
      }
    }
    Config config = validate_table(*config_table, record.schema, location_of(table), subject, diagnostics_);
    if (record.schema.find("observation") != nullptr && !experiment_.observation.empty()) {
      apply_override(config, record.schema, "observation=" + experiment_.observation,
                     subject + " from [experiment] observation", diagnostics_);
    }
    if (experiment_.smoke) {
      // A [smoke] key applies to the variants whose policy has it (GAM's tokenizer
      // keys are not the baseline's); a key no variant has is reported afterwards.
      for (const auto& assignment : smoke_config_.string_list("set")) {
        const std::string key = assignment.substr(0, assignment.find('='));
        if (record.schema.find(key) == nullptr) continue;
        smoke_keys_used_.insert(key);
        apply_override(config, record.schema, assignment, subject + " from [smoke] set", diagnostics_);
      }
    }
    for (const auto& assignment : overrides_) apply_override(config, record.schema, assignment, subject, diagnostics_);
    return config;
  }

  void check_smoke_keys_used() {
    if (!experiment_.smoke) return;
    for (const auto& assignment : smoke_config_.string_list("set")) {
      const std::string key = assignment.substr(0, assignment.find('='));
      if (smoke_keys_used_.contains(key)) continue;
      diagnostics_.push_back({location_of(*root_.at_path("smoke.set").node()),
                              "[smoke] set '" + assignment + "': no variant's policy has the key '" + key + "'"});
    }
  }

  void check_variant_id(const std::string& id, const toml::node& where, const std::string& what) {
    if (ids_.empty() || ids_.contains(id)) return;
    std::vector<std::string> known(ids_.begin(), ids_.end());
    std::string message = what + " '" + id + "' is not a variant id";
    if (auto guess = nearest(id, known)) message += " (did you mean '" + *guess + "'?)";
    diagnostics_.push_back({location_of(where), message});
  }

  void read_claims() {
    const toml::node* claims_node = root_.get("claim");
    if (claims_node == nullptr) return;
    const toml::array* claims = claims_node->as_array();
    if (claims == nullptr || !claims->is_array_of_tables()) {
      diagnostics_.push_back({location_of(*claims_node), "expected [[claim]] tables"});
      return;
    }
    for (const toml::node& element : *claims) read_claim(*element.as_table());
  }

  void read_claim(const toml::table& table) {
    const Config fields = validate_table(table, claim_schema(), location_of(table), "[[claim]]", diagnostics_);
    if (!fields.contains("text") || !fields.contains("better")) return;
    ExperimentClaim claim{fields.string("text"), fields.string("better"), fields.string("worse"), fields.string("suite"),
                          std::nullopt, fields.string_list("gap_shrinks_to")};
    if (table.contains("entropy_above")) {
      if (!fields.contains("entropy_above")) return;  // out of range or not a number: already reported
      claim.entropy_above = fields.real("entropy_above");
    }
    if (claim.worse.empty() == !claim.entropy_above.has_value()) {
      diagnostics_.push_back({location_of(table), "[[claim]] '" + claim.text +
                                                      "' needs worse = \"variant\" (better solves more) or "
                                                      "entropy_above = 0..1 (better keeps its modes), one of the two"});
      return;
    }
    const auto& suites = experiment_.suites;
    if (!claim.suite.empty() &&
        std::none_of(suites.begin(), suites.end(), [&](const ExperimentSuite& s) { return s.id == claim.suite; })) {
      diagnostics_.push_back({location_of(*table.get("suite")),
                              "[[claim]] suite '" + claim.suite + "' is not a [[suite]] id of this experiment"});
    }
    check_variant_id(claim.better, *table.get("better"), "[[claim]] better");
    if (!claim.worse.empty()) check_variant_id(claim.worse, *table.get("worse"), "[[claim]] worse");
    if (claim.better == claim.worse) {
      diagnostics_.push_back({location_of(table), "[[claim]] compares '" + claim.better + "' with itself"});
    }
    if (table.contains("gap_shrinks_to")) check_gap_pair(claim, table);
    experiment_.claims.push_back(std::move(claim));
  }

  // gap_shrinks_to: two distinct variant ids, a pair other than better and worse.
  void check_gap_pair(const ExperimentClaim& claim, const toml::table& table) {
    const toml::node& where = *table.get("gap_shrinks_to");
    const std::vector<std::string>& pair = claim.gap_shrinks_to;
    if (pair.size() != 2 || pair[0] == pair[1] || claim.worse.empty() ||
        (pair[0] == claim.better && pair[1] == claim.worse)) {
      diagnostics_.push_back({location_of(where), "[[claim]] '" + claim.text +
                                                      "' gap_shrinks_to must be [\"better\", \"worse\"]: two "
                                                      "different variant ids, beside worse, other than better and worse"});
      return;
    }
    for (const std::string& id : pair) check_variant_id(id, where, "[[claim]] gap_shrinks_to");
  }

  void read_representation() {
    check_variant_id(experiment_.reference, *root_.at_path("experiment.reference").node(), "reference");
    RepresentationSettings& settings = experiment_.representation;
    if (representation_.contains("variants")) {
      settings.variants = representation_.string_list("variants");
      const toml::array* listed = root_.at_path("representation.variants").as_array();
      for (std::size_t i = 0; i < settings.variants.size(); ++i) {
        check_variant_id(settings.variants[i], *listed->get(i), "[representation] variant");
      }
    }
    if (!settings.variants.empty() && !experiment_.suites.empty()) {
      diagnostics_.push_back({location_of(*root_.at_path("representation.variants").node()),
                              "[representation] analyses one checkpoint per variant; an experiment with [[suite]] "
                              "tables has one per suite (not supported)"});
    }
    if (representation_.contains("noise_seeds")) settings.noise_seeds = representation_.integer("noise_seeds");
    // At smoke scale the analysis follows the smoke's seeds.
    const auto& seeds = experiment_.training_seeds;
    if (!seeds.empty()) settings.training_seed = seeds.front();
    if (!representation_.contains("training_seed") || representation_.integer("training_seed") < 0 ||
        experiment_.smoke) {
      return;
    }
    settings.training_seed = representation_.integer("training_seed");
    if (std::find(seeds.begin(), seeds.end(), settings.training_seed) == seeds.end()) {
      diagnostics_.push_back({location_of(*root_.at_path("representation.training_seed").node()),
                              "[representation] training_seed " + std::to_string(settings.training_seed) +
                                  " is not one of the experiment's training seeds"});
    }
  }

  // Each row's reference is a variant other than itself; [experiment] reference is the
  // default of every other row.
  void resolve_references() {
    for (const auto& [variant, reference, node] : reference_nodes_) {
      check_variant_id(reference, *node, "[[variant]] reference");
      if (reference == variant) {
        diagnostics_.push_back({location_of(*node), "variant '" + variant + "' names itself as its reference"});
      }
    }
    for (auto& variant : experiment_.variants) {
      if (variant.reference.empty() && variant.id != experiment_.reference) variant.reference = experiment_.reference;
    }
  }

  struct RowReference {
    std::string variant, reference;
    const toml::node* node;
  };

  const toml::table root_;
  const std::string file_location_;
  const PluginRegistry& plugins_;
  const std::vector<std::string>& overrides_;
  std::vector<ConfigDiagnostic> diagnostics_;
  Experiment experiment_;
  Config meta_, data_, smoke_config_, representation_;
  const toml::node* suites_node_ = nullptr;
  const toml::node* tasks_node_ = nullptr;
  std::set<std::string> ids_, smoke_keys_used_;
  std::vector<RowReference> reference_nodes_;
};

}  // namespace

Experiment load_experiment(const std::filesystem::path& path, const PluginRegistry& plugins, bool smoke,
                           const std::vector<std::string>& overrides) {
  return ExperimentReader(path, plugins, smoke, overrides).read();
}

}  // namespace gambench::host
