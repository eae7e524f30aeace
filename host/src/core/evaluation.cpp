#include "core/evaluation.hpp"

#include <iostream>
#include <memory>
#include <sstream>
#include <unistd.h>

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

std::function<void(const EpisodeRecord&, std::size_t, std::size_t)> episode_counter_on_stderr() {
  constexpr std::size_t kGridEpisodes = 24;
  auto successes = std::make_shared<std::int64_t>(0);
  const bool tty = isatty(STDERR_FILENO);
  return [successes, tty](const EpisodeRecord& record, std::size_t done, std::size_t total) {
    *successes += record.outcome.success;
    if (!record.outcome.error.empty()) {
      std::cerr << (tty ? "\n" : "") << record.task << ": " << record.outcome.error << "\n";
    }
    const bool last = done == total;
    if (!tty && done % kGridEpisodes != 0 && !last) return;
    std::cerr << (tty ? "\r" : "") << "evaluate " << done << "/" << total << " episodes, " << *successes
              << " successes" << (tty && !last ? "" : "\n") << std::flush;
  };
}

std::vector<EpisodeRecord> evaluate_policy(
    const PluginRegistry& plugins, Policy& policy, const EvaluationRequest& request,
    const std::function<void(const EpisodeRecord&, std::size_t, std::size_t)>& on_episode,
    const EvaluationStepObserver& on_step) {
  std::vector<std::string> overrides;
  if (policy.observed_image_size() > 0) overrides.push_back("image_size=" + std::to_string(policy.observed_image_size()));
  overrides.insert(overrides.end(), request.task_overrides.begin(), request.task_overrides.end());
  std::vector<std::pair<std::shared_ptr<Task>, std::vector<EpisodeSpec>>> plan;
  std::size_t total = 0;
  for (const auto& name : request.tasks) {
    auto task = make_task(plugins, name, overrides);
    std::vector<EpisodeSpec> specs;
    for (const Shift& shift : request.shifts) {
      for (EpisodeSpec spec : evaluation_episodes(*task, request.noise_seeds)) {
        spec.shift = shift;
        specs.push_back(spec);
      }
    }
    total += specs.size();
    plan.emplace_back(std::move(task), std::move(specs));
  }
  std::vector<EpisodeRecord> records;
  for (std::size_t t = 0; t < plan.size(); ++t) {
    for (const EpisodeSpec& spec : plan[t].second) {
      PolicyStepObserver observer;
      if (on_step) observer = [&, episode = records.size()](const PolicyStep& s) { on_step(episode, spec, s); };
      records.push_back({request.tasks[t], run_policy_episode(*plan[t].first, policy, spec, observer)});
      if (on_episode) on_episode(records.back(), records.size(), total);
    }
  }
  return records;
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
          {"failure_reason", o.failure_reason},
          {"error", o.error},
          {"diagnostics", diagnostics}};
}

}  // namespace gambench::host
