#include "config/scale_overrides.hpp"

#include <nlohmann/json.hpp>
#include <sstream>

#include "config/config_loader.hpp"

namespace gambench::host {
namespace {

using nlohmann::json;

std::string seed_list(const std::vector<std::int64_t>& seeds) {
  std::string text;
  for (const auto seed : seeds) text += (text.empty() ? "" : ",") + std::to_string(seed);
  return text;
}

std::string seconds_text(double seconds) {
  std::ostringstream text;
  text << seconds;
  return text.str();
}

void put_seconds(json& out, const char* key, const std::optional<double>& seconds) {
  if (seconds) out[key] = *seconds;
}

std::optional<double> seconds_of(const json& in, const char* key) {
  if (!in.contains(key)) return std::nullopt;
  return in.at(key).get<double>();
}

}  // namespace

Experiment load_experiment_at_scale(const std::filesystem::path& file, const PluginRegistry& plugins,
                                    const ScaleOverrides& scale) {
  Experiment experiment = load_experiment(file, plugins, scale.smoke, scale.settings);
  if (scale.demos_per_task > 0) experiment.demos_per_task = scale.demos_per_task;
  if (!scale.training_seeds.empty()) experiment.training_seeds = scale.training_seeds;
  if (!scale.noise_seeds.empty()) experiment.noise_seeds = scale.noise_seeds;
  if (scale.call_seconds) experiment.limits.call_seconds = *scale.call_seconds;
  if (scale.episode_seconds) experiment.limits.episode_seconds = *scale.episode_seconds;
  if (scale.cell_seconds) experiment.limits.cell_seconds = *scale.cell_seconds;
  return experiment;
}

std::string scale_overrides_json(const ScaleOverrides& scale) {
  json out = {{"smoke", scale.smoke},
              {"settings", scale.settings},
              {"demos_per_task", scale.demos_per_task},
              {"training_seeds", scale.training_seeds},
              {"noise_seeds", scale.noise_seeds}};
  put_seconds(out, "call_seconds", scale.call_seconds);
  put_seconds(out, "episode_seconds", scale.episode_seconds);
  put_seconds(out, "cell_seconds", scale.cell_seconds);
  return out.dump();
}

ScaleOverrides parse_scale_overrides(const std::string& text, const std::string& where) {
  const json in = json::parse(text, nullptr, false);
  try {
    if (!in.is_object()) throw std::invalid_argument("not a JSON object");
    ScaleOverrides scale;
    scale.smoke = in.value("smoke", false);
    scale.settings = in.value("settings", std::vector<std::string>{});
    scale.demos_per_task = in.value("demos_per_task", std::int64_t{0});
    scale.training_seeds = in.value("training_seeds", std::vector<std::int64_t>{});
    scale.noise_seeds = in.value("noise_seeds", std::vector<std::int64_t>{});
    scale.call_seconds = seconds_of(in, "call_seconds");
    scale.episode_seconds = seconds_of(in, "episode_seconds");
    scale.cell_seconds = seconds_of(in, "cell_seconds");
    return scale;
  } catch (const std::exception& e) {
    throw ConfigErrors({ConfigDiagnostic{where, std::string("not the scale overrides 'gambench run' passes (") +
                                                    e.what() + "): " + text}});
  }
}

std::string describe_scale(const ScaleOverrides& scale) {
  std::string text;
  auto flag = [&](const std::string& name, const std::string& value = "") {
    text += (text.empty() ? "" : " ") + name + (value.empty() ? "" : " " + value);
  };
  if (scale.smoke) flag("--smoke");
  for (const auto& setting : scale.settings) flag("--set", setting);
  if (scale.demos_per_task > 0) flag("--demos-per-task", std::to_string(scale.demos_per_task));
  if (!scale.training_seeds.empty()) flag("--training-seeds", seed_list(scale.training_seeds));
  if (!scale.noise_seeds.empty()) flag("--noise-seeds", seed_list(scale.noise_seeds));
  if (scale.call_seconds) flag("--call-timeout", seconds_text(*scale.call_seconds));
  if (scale.episode_seconds) flag("--episode-timeout", seconds_text(*scale.episode_seconds));
  if (scale.cell_seconds) flag("--cell-timeout", seconds_text(*scale.cell_seconds));
  return text;
}

}  // namespace gambench::host
