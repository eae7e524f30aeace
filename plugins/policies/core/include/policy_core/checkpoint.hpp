// A policy checkpoint directory: manifest.json (variant, build fingerprint, data key,
// effective config, metrics) beside the weights. Loading one written by another
// variant, or by an incompatible build, is refused with both named.
#pragma once

#include <filesystem>
#include <gambench/config.hpp>
#include <string>
#include <vector>

namespace gambench::policy_core {

struct CheckpointManifest {
  std::string variant;
  std::string fingerprint;
  std::string data_key;
  std::vector<std::pair<std::string, std::string>> config;   // key, value as JSON text
  std::vector<std::pair<std::string, double>> metrics;
};

std::string config_value_text(const ConfigValue& value);

void write_manifest(const std::filesystem::path& dir, const CheckpointManifest& manifest);
// Throws std::runtime_error naming the directory, and both variants if they differ.
CheckpointManifest read_manifest(const std::filesystem::path& dir, const std::string& expected_variant);

}  // namespace gambench::policy_core
