#include "config/experiment.hpp"

#include <algorithm>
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
  schema.add({"worse", ValueKind::string, std::nullopt, {}, {}, {}, "variant id it is compared with"});
  schema.string("suite", "", "judge the claim on this [[suite]]'s episodes only (default: every column)");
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

}  // namespace

Experiment load_experiment(const std::filesystem::path& path, const PluginRegistry& plugins, bool smoke,
                           const std::vector<std::string>& overrides) {
  const toml::table root = parse_toml_file(path);
  const std::string file_location = path.string() + ":1:1";
  std::vector<ConfigDiagnostic> diagnostics;

  for (auto&& [key, node] : root) {
    const std::string name(key.str());
    bool known = false;
    for (const auto& top : kTopLevelKeys) known = known || top == name;
    if (!known) {
      std::string message = "unknown top-level key '" + name + "'";
      if (auto guess = nearest(name, kTopLevelKeys)) message += " (did you mean '" + *guess + "'?)";
      diagnostics.push_back({location_of(key.source()), message});
    }
  }

  Experiment experiment;
  experiment.source = path;
  experiment.smoke = smoke;
  const Config meta = validate_table(section(root, "experiment", diagnostics), experiment_schema(),
                                     file_location, "[experiment]", diagnostics);
  const Config data = validate_table(section(root, "data", diagnostics), data_schema(), file_location, "[data]",
                                     diagnostics);
  const Config smoke_config = validate_table(section(root, "smoke", diagnostics), smoke_schema(), file_location,
                                             "[smoke]", diagnostics);
  const Config limits = validate_table(section(root, "limits", diagnostics), limits_schema(), file_location,
                                       "[limits]", diagnostics);
  if (limits.contains("call_seconds")) experiment.limits.call_seconds = limits.real("call_seconds");
  if (limits.contains("episode_seconds")) experiment.limits.episode_seconds = limits.real("episode_seconds");
  if (limits.contains("cell_seconds")) experiment.limits.cell_seconds = limits.real("cell_seconds");
  const Config slurm = validate_table(section(root, "slurm", diagnostics), slurm_schema(), file_location, "[slurm]",
                                      diagnostics);
  const Config representation = validate_table(section(root, "representation", diagnostics), representation_schema(),
                                               file_location, "[representation]", diagnostics);
  if (slurm.contains("partition")) experiment.slurm.partition = slurm.string("partition");
  if (slurm.contains("time")) experiment.slurm.time = slurm.string("time");
  if (slurm.contains("cpus")) experiment.slurm.cpus = slurm.integer("cpus");
  if (slurm.contains("mem")) experiment.slurm.mem = slurm.string("mem");
  if (slurm.contains("sbatch_args")) experiment.slurm.sbatch_args = slurm.string_list("sbatch_args");
  // A key that failed validation is reported and absent; the rest is still checked.
  const toml::node* suites_node = root.get("suite");
  const toml::node* tasks_node = root.at_path("experiment.tasks").node();
  if (suites_node != nullptr) experiment.suites = read_suites(*suites_node, plugins, diagnostics);
  if (smoke && smoke_config.contains("tasks_per_suite") && smoke_config.integer("tasks_per_suite") > 0) {
    const auto keep = static_cast<std::size_t>(smoke_config.integer("tasks_per_suite"));
    for (auto& suite : experiment.suites) suite.tasks.resize(std::min(keep, suite.tasks.size()));
  }
  if (suites_node != nullptr && tasks_node != nullptr) {
    diagnostics.push_back({location_of(*tasks_node), "give either [experiment] tasks or [[suite]] tables, not both"});
  }
  if (suites_node == nullptr && tasks_node == nullptr) {
    diagnostics.push_back({file_location, "[experiment] needs 'tasks' (or [[suite]] tables)"});
  }
  if (!meta.contains("name") || !meta.contains("reference") || (suites_node == nullptr && tasks_node == nullptr)) {
    throw_if_any(std::move(diagnostics));
  }
  experiment.name = meta.string("name");
  experiment.title = meta.string("title");
  experiment.question = meta.string("question");
  if (tasks_node != nullptr && meta.contains("tasks")) experiment.tasks = meta.string_list("tasks");
  for (const auto& suite : experiment.suites) {
    experiment.tasks.insert(experiment.tasks.end(), suite.tasks.begin(), suite.tasks.end());
  }
  experiment.reference = meta.string("reference");
  if (meta.contains("observation")) experiment.observation = meta.string("observation");
  if (meta.contains("training_seeds")) experiment.training_seeds = meta.integer_list("training_seeds");
  if (meta.contains("noise_seeds")) experiment.noise_seeds = meta.integer_list("noise_seeds");
  if (meta.contains("shifts")) experiment.shifts = meta.string_list("shifts");
  if (data.contains("demos_per_task")) experiment.demos_per_task = data.integer("demos_per_task");
  if (data.contains("held_out_demos_per_task")) experiment.held_out_demos_per_task = data.integer("held_out_demos_per_task");
  if (data.contains("seed")) experiment.data_seed = data.integer("seed");
  if (data.contains("image_size")) experiment.image_size = data.integer("image_size");
  if (data.contains("wrist_camera")) experiment.wrist_camera = data.boolean("wrist_camera");
  for (std::size_t i = 0; i < experiment.shifts.size(); ++i) {
    try {
      parse_shift(experiment.shifts[i]);
    } catch (const std::invalid_argument& e) {
      diagnostics.push_back({location_of(*root.at_path("experiment.shifts").as_array()->get(i)), e.what()});
    }
  }
  if (meta.contains("shifts") && experiment.shifts.empty()) {
    diagnostics.push_back({file_location, "'shifts' lists no shift (use [\"none\"])"});
  }
  if (experiment.observation == "rgb" && experiment.image_size == 0 && data.contains("image_size")) {
    diagnostics.push_back({file_location, "rgb experiments need [data] image_size > 0 (frames to record)"});
  }
  if (experiment.wrist_camera && experiment.image_size == 0) {
    diagnostics.push_back({file_location, "[data] wrist_camera = true records frames at image_size, which is 0; set "
                                          "[data] image_size > 0"});
  }
  if (smoke) {
    if (smoke_config.contains("training_seeds")) experiment.training_seeds = smoke_config.integer_list("training_seeds");
    if (smoke_config.contains("noise_seeds")) experiment.noise_seeds = smoke_config.integer_list("noise_seeds");
    if (smoke_config.contains("demos_per_task")) experiment.demos_per_task = smoke_config.integer("demos_per_task");
    if (smoke_config.contains("held_out_demos_per_task")) {
      experiment.held_out_demos_per_task = smoke_config.integer("held_out_demos_per_task");
    }
  }

  if (tasks_node != nullptr) {
    if (meta.contains("tasks") && experiment.tasks.empty()) {
      diagnostics.push_back({location_of(*tasks_node), "'tasks' lists no task"});
    }
    check_task_names(*tasks_node, plugins, diagnostics);
  }
  if (meta.contains("training_seeds") && experiment.training_seeds.empty()) {
    diagnostics.push_back({file_location, "no training seed"});
  }
  if (meta.contains("noise_seeds") && experiment.noise_seeds.empty()) {
    diagnostics.push_back({file_location, "no noise seed"});
  }

  const toml::node* variants_node = root.get("variant");
  const toml::array* variants = variants_node != nullptr ? variants_node->as_array() : nullptr;
  if (variants == nullptr || variants->empty() || !variants->is_array_of_tables()) {
    diagnostics.push_back({variants_node != nullptr ? location_of(*variants_node) : file_location,
                           "expected one or more [[variant]] tables"});
    throw_if_any(std::move(diagnostics));
  }

  std::set<std::string> ids, smoke_keys_used;
  struct RowReference {
    std::string variant, reference;
    const toml::node* node;
  };
  std::vector<RowReference> reference_nodes;
  for (const toml::node& element : *variants) {
    const toml::table& table = *element.as_table();
    const std::string where = location_of(table);
    const Config fields = validate_table(table, variant_schema(), where, "[[variant]]", diagnostics, {}, {"config"});
    if (!fields.contains("id") || !fields.contains("policy")) continue;

    ExperimentVariant variant;
    variant.id = fields.string("id");
    variant.label = fields.string("label").empty() ? variant.id : fields.string("label");
    variant.policy = fields.string("policy");
    variant.reference = fields.string("reference");
    variant.paper = fields.real_list("paper");
    const std::size_t columns = experiment.suites.empty() ? experiment.tasks.size() * experiment.shifts.size()
                                                          : experiment.suites.size();
    if (!variant.paper.empty() && variant.paper.size() != columns) {
      diagnostics.push_back({location_of(*table.get("paper")), "'paper' gives " + std::to_string(variant.paper.size()) +
                                                                   " rate(s); the table has " + std::to_string(columns) +
                                                                   " column(s)"});
    }
    if (!variant.reference.empty()) reference_nodes.push_back({variant.id, variant.reference, table.get("reference")});
    if (!ids.insert(variant.id).second) {
      diagnostics.push_back({location_of(*table.get("id")), "duplicate variant id '" + variant.id + "'"});
    }
    const PluginRecord* record = plugins.find(PluginKind::policy, variant.policy);
    if (record == nullptr) {
      diagnostics.push_back({location_of(*table.get("policy")), unknown_plugin(PluginKind::policy, variant.policy, plugins)});
      continue;
    }
    const std::string subject = "policy '" + variant.policy + "' (variant '" + variant.id + "')";
    static const toml::table no_config;
    const toml::table* config_table = &no_config;
    if (const toml::node* config_node = table.get("config")) {
      if (config_node->is_table()) {
        config_table = config_node->as_table();
      } else {
        diagnostics.push_back({location_of(*config_node), "'config' must be a table"});
      }
    }
    variant.config = validate_table(*config_table, record->schema, where, subject, diagnostics);
    if (record->schema.find("observation") != nullptr && !experiment.observation.empty()) {
      apply_override(variant.config, record->schema, "observation=" + experiment.observation,
                     subject + " from [experiment] observation", diagnostics);
    }
    if (smoke) {
      // A [smoke] key applies to the variants whose policy has it (GAM's tokenizer
      // keys are not the baseline's); a key no variant has is reported below.
      for (const auto& assignment : smoke_config.string_list("set")) {
        const std::string key = assignment.substr(0, assignment.find('='));
        if (record->schema.find(key) == nullptr) continue;
        smoke_keys_used.insert(key);
        apply_override(variant.config, record->schema, assignment, subject + " from [smoke] set", diagnostics);
      }
    }
    for (const auto& assignment : overrides) {
      apply_override(variant.config, record->schema, assignment, subject, diagnostics);
    }
    experiment.variants.push_back(std::move(variant));
  }
  if (smoke) {
    for (const auto& assignment : smoke_config.string_list("set")) {
      const std::string key = assignment.substr(0, assignment.find('='));
      if (!smoke_keys_used.contains(key)) {
        diagnostics.push_back({location_of(*root.at_path("smoke.set").node()),
                               "[smoke] set '" + assignment + "': no variant's policy has the key '" + key + "'"});
      }
    }
  }
  auto check_variant_id = [&](const std::string& id, const toml::node& where, const std::string& what) {
    if (ids.empty() || ids.contains(id)) return;
    std::vector<std::string> known(ids.begin(), ids.end());
    std::string message = what + " '" + id + "' is not a variant id";
    if (auto guess = nearest(id, known)) message += " (did you mean '" + *guess + "'?)";
    diagnostics.push_back({location_of(where), message});
  };
  if (const toml::node* claims_node = root.get("claim")) {
    const toml::array* claims = claims_node->as_array();
    if (claims == nullptr || !claims->is_array_of_tables()) {
      diagnostics.push_back({location_of(*claims_node), "expected [[claim]] tables"});
    } else {
      for (const toml::node& element : *claims) {
        const toml::table& table = *element.as_table();
        const Config fields = validate_table(table, claim_schema(), location_of(table), "[[claim]]", diagnostics);
        if (!fields.contains("text") || !fields.contains("better") || !fields.contains("worse")) continue;
        ExperimentClaim claim{fields.string("text"), fields.string("better"), fields.string("worse"),
                              fields.string("suite")};
        if (!claim.suite.empty() && std::none_of(experiment.suites.begin(), experiment.suites.end(),
                                                 [&](const ExperimentSuite& s) { return s.id == claim.suite; })) {
          diagnostics.push_back({location_of(*table.get("suite")), "[[claim]] suite '" + claim.suite +
                                                                       "' is not a [[suite]] id of this experiment"});
        }
        check_variant_id(claim.better, *table.get("better"), "[[claim]] better");
        check_variant_id(claim.worse, *table.get("worse"), "[[claim]] worse");
        if (claim.better == claim.worse) {
          diagnostics.push_back({location_of(table), "[[claim]] compares '" + claim.better + "' with itself"});
        }
        experiment.claims.push_back(std::move(claim));
      }
    }
  }
  check_variant_id(experiment.reference, *root.at_path("experiment.reference").node(), "reference");
  if (representation.contains("variants")) {
    experiment.representation.variants = representation.string_list("variants");
    const toml::array* listed = root.at_path("representation.variants").as_array();
    for (std::size_t i = 0; i < experiment.representation.variants.size(); ++i) {
      check_variant_id(experiment.representation.variants[i], *listed->get(i), "[representation] variant");
    }
  }
  if (!experiment.representation.variants.empty() && !experiment.suites.empty()) {
    diagnostics.push_back({location_of(*root.at_path("representation.variants").node()),
                           "[representation] analyses one checkpoint per variant; an experiment with [[suite]] "
                           "tables has one per suite (not supported)"});
  }
  if (representation.contains("noise_seeds")) experiment.representation.noise_seeds = representation.integer("noise_seeds");
  // At smoke scale the analysis follows the smoke's seeds.
  if (!experiment.training_seeds.empty()) experiment.representation.training_seed = experiment.training_seeds.front();
  if (representation.contains("training_seed") && representation.integer("training_seed") >= 0 && !smoke) {
    experiment.representation.training_seed = representation.integer("training_seed");
    if (std::find(experiment.training_seeds.begin(), experiment.training_seeds.end(),
                  experiment.representation.training_seed) == experiment.training_seeds.end()) {
      diagnostics.push_back({location_of(*root.at_path("representation.training_seed").node()),
                             "[representation] training_seed " +
                                 std::to_string(experiment.representation.training_seed) +
                                 " is not one of the experiment's training seeds"});
    }
  }
  for (const auto& [variant, reference, node] : reference_nodes) {
    check_variant_id(reference, *node, "[[variant]] reference");
    if (reference == variant) {
      diagnostics.push_back({location_of(*node), "variant '" + variant + "' names itself as its reference"});
    }
  }
  for (auto& variant : experiment.variants) {
    if (variant.reference.empty() && variant.id != experiment.reference) variant.reference = experiment.reference;
  }
  throw_if_any(std::move(diagnostics));
  return experiment;
}

}  // namespace gambench::host
