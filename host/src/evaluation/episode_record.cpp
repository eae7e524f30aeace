#include "evaluation/episode_record.hpp"

#include "files/demo_file.hpp"

namespace gambench::host {

nlohmann::json diagnostics_json(const std::vector<NamedValue>& diagnostics) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& d : diagnostics) out[d.name] = d.value;
  return out;
}

nlohmann::json to_json(const EpisodeRecord& record) {
  const EpisodeOutcome& o = record.outcome;
  return {{"task", record.task},
          {"spec", nlohmann::json::parse(to_json(o.spec))},
          {"shift", shift_name(o.spec.shift)},
          {"seed", o.spec.seed},
          {"index", o.spec.index},
          {"success", o.success},
          {"success_strict", o.success_strict},
          {"grasped", o.grasped},
          {"steps", o.steps},
          {"stages_completed", o.stages_completed},
          {"stages", o.stages},
          {"failure_reason", o.failure_reason},
          {"error", o.error},
          {"diagnostics", diagnostics_json(o.diagnostics)}};
}


EpisodeRecord episode_record_from_json(const nlohmann::json& json) {
  EpisodeRecord record;
  record.task = json.at("task").get<std::string>();
  EpisodeOutcome& o = record.outcome;
  o.spec = episode_spec_from_json(json.at("spec").dump());
  o.success = json.at("success").get<bool>();
  o.success_strict = json.at("success_strict").get<bool>();
  o.grasped = json.at("grasped").get<bool>();
  o.steps = json.at("steps").get<int>();
  // Recorded before goals had stages: one stage, its completion not recorded (-1).
  o.stages = json.value("stages", 1);
  o.stages_completed = json.value("stages_completed", -1);
  o.failure_reason = json.at("failure_reason").get<std::string>();
  o.error = json.at("error").get<std::string>();
  for (const auto& [name, value] : json.at("diagnostics").items()) o.diagnostics.push_back({name, value.get<double>()});
  return record;
}

}  // namespace gambench::host
