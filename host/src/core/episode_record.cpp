#include "core/episode_record.hpp"

#include <sstream>
#include <stdexcept>

#include "core/demo_file.hpp"

namespace gambench::host {

Shift parse_shift(const std::string& text) {
  const auto colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  Shift shift;
  if (kind == "none") return shift;
  if (kind == "visual") shift.kind = ShiftKind::visual;
  else if (kind == "camera") shift.kind = ShiftKind::camera;
  else if (kind == "dynamics") shift.kind = ShiftKind::dynamics;
  else throw std::invalid_argument("shift '" + text + "': kind must be none, visual, camera or dynamics");
  shift.magnitude = 1.0;
  if (colon != std::string::npos) {
    try {
      std::size_t used = 0;
      shift.magnitude = std::stod(text.substr(colon + 1), &used);
      if (used != text.size() - colon - 1) throw std::invalid_argument("trailing text");
    } catch (const std::exception&) {
      throw std::invalid_argument("shift '" + text + "': magnitude must be a number in [0, 1]");
    }
  }
  if (!(shift.magnitude >= 0 && shift.magnitude <= 1)) {
    throw std::invalid_argument("shift '" + text + "': magnitude must be in [0, 1]");
  }
  return shift;
}

std::string shift_name(const Shift& shift) {
  const char* kind = shift.kind == ShiftKind::visual   ? "visual"
                     : shift.kind == ShiftKind::camera ? "camera"
                     : shift.kind == ShiftKind::dynamics ? "dynamics"
                                                         : "none";
  if (shift.kind == ShiftKind::none || shift.magnitude == 1.0) return kind;
  std::ostringstream out;
  out << kind << ":" << shift.magnitude;
  return out.str();
}

nlohmann::json to_json(const EpisodeRecord& record) {
  const EpisodeOutcome& o = record.outcome;
  nlohmann::json diagnostics = nlohmann::json::object();
  for (const auto& d : o.diagnostics) diagnostics[d.name] = d.value;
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
          {"diagnostics", diagnostics}};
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
