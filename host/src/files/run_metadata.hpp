// What is recorded beside every result: which code, built how, run where and when.
#pragma once

#include <chrono>
#include <string>

#include <gambench/config.hpp>
#include <nlohmann/json.hpp>

namespace gambench::host {

// The commit the host was built from (generated at build time), and whether the work
// tree had uncommitted changes to tracked files then.
const char* git_commit();
bool git_dirty();

std::string host_name();
// What the work ran on, as google/benchmark's context names it: the CPU model, the
// logical CPUs and those this process may use, OMP_NUM_THREADS (null when unset) and
// the 1-minute load average (a loaded machine explains a slow cell).
nlohmann::json machine_block();
std::string iso8601_utc(std::chrono::system_clock::time_point time);

struct RunContext {
  std::string command;  // the command line that produced the results
  std::chrono::system_clock::time_point start = std::chrono::system_clock::now();
  std::chrono::system_clock::time_point end = start;
  nlohmann::json config = nlohmann::json::object();  // the full effective configuration
  nlohmann::json seeds = nlohmann::json::array();
};

inline constexpr int kResultSchemaVersion = 1;

// The context block written before the data in every JSON result (schema version,
// commit, build fingerprint, host, machine, start/end/wall time, configuration, seeds).
nlohmann::json context_block(const RunContext& context);

nlohmann::json to_json(const ConfigValue& value);
nlohmann::json to_json(const Config& config);

}  // namespace gambench::host
