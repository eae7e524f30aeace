#include "policy_core/checkpoint.hpp"

#include <fstream>
#include <gambench/fingerprint.hpp>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace gambench::policy_core {

std::string config_value_text(const ConfigValue& value) {
  return std::visit([](const auto& v) { return nlohmann::json(v).dump(); }, value);
}

void write_manifest(const std::filesystem::path& dir, const CheckpointManifest& manifest) {
  nlohmann::json j = {{"variant", manifest.variant},
                      {"build_fingerprint", manifest.fingerprint},
                      {"data_key", manifest.data_key},
                      {"config", nlohmann::json::object()},
                      {"metrics", nlohmann::json::object()}};
  for (const auto& [key, text] : manifest.config) j["config"][key] = nlohmann::json::parse(text);
  for (const auto& [key, value] : manifest.metrics) j["metrics"][key] = value;
  std::ofstream out(dir / "manifest.json");
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + (dir / "manifest.json").string());
}

CheckpointManifest read_manifest(const std::filesystem::path& dir, const std::string& expected_variant) {
  std::ifstream in(dir / "manifest.json");
  if (!in) throw std::runtime_error(dir.string() + ": not a checkpoint (no manifest.json)");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw std::runtime_error((dir / "manifest.json").string() + ": not valid JSON: " + e.what());
  }
  CheckpointManifest m;
  m.variant = j.value("variant", "");
  m.fingerprint = j.value("build_fingerprint", "");
  m.data_key = j.value("data_key", "");
  if (m.variant != expected_variant) {
    throw std::runtime_error(dir.string() + ": checkpoint of policy '" + m.variant + "', cannot be loaded by '" +
                             expected_variant + "'");
  }
  if (m.fingerprint != GAMBENCH_BUILD_FINGERPRINT) {
    throw std::runtime_error(dir.string() + ": checkpoint built by " + m.fingerprint + ", this plugin is " +
                             GAMBENCH_BUILD_FINGERPRINT);
  }
  for (const auto& [key, value] : j.at("config").items()) m.config.emplace_back(key, value.dump());
  for (const auto& [key, value] : j.at("metrics").items()) m.metrics.emplace_back(key, value.get<double>());
  return m;
}

}  // namespace gambench::policy_core
