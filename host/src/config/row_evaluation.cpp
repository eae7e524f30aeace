#include "config/row_evaluation.hpp"

namespace gambench::host {
namespace {

ConfigSchema row_evaluation_schema() {
  ConfigSchema schema;
  schema.real("temporal_ensemble", 0.01, 0.0, {},
              "ACT's temporal ensembling: act() at every step, the overlapping chunks averaged with weights "
              "exp(-m i), i = 0 the oldest (ACT: m = 0.01)");
  return schema;
}

}  // namespace

RowEvaluation read_row_evaluation(const toml::node& node, const std::string& subject,
                                  std::vector<ConfigDiagnostic>& diagnostics) {
  RowEvaluation evaluation;
  const toml::table* table = node.as_table();
  if (table == nullptr || table->empty()) {
    diagnostics.push_back({location_of(node), subject + ": 'evaluation' must be a table that sets something, e.g. "
                                                        "evaluation = { temporal_ensemble = 0.01 }"});
    return evaluation;
  }
  const Config values =
      validate_table(*table, row_evaluation_schema(), location_of(node), subject + " evaluation", diagnostics);
  if (table->contains("temporal_ensemble") && values.contains("temporal_ensemble")) {
    evaluation.temporal_ensemble = values.real("temporal_ensemble");
  }
  return evaluation;
}

}  // namespace gambench::host
