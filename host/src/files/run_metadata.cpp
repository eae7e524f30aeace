#include "files/run_metadata.hpp"

#include <cstdlib>
#include <ctime>
#include <fstream>
#include <sched.h>
#include <unistd.h>

#include <gambench/build_config.hpp>

#include "plugin_loading/plugin_registry.hpp"

namespace gambench::host {

std::string host_name() {
  char buffer[256] = {};
  if (::gethostname(buffer, sizeof(buffer) - 1) != 0) return "unknown";
  return buffer;
}

std::string iso8601_utc(std::chrono::system_clock::time_point time) {
  const std::time_t seconds = std::chrono::system_clock::to_time_t(time);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof(buffer), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

namespace {

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) != 0) continue;
    const auto colon = line.find(':');
    if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
  }
  return "unknown";
}

}  // namespace

nlohmann::json machine_block() {
  cpu_set_t usable;
  CPU_ZERO(&usable);
  const bool affinity = ::sched_getaffinity(0, sizeof(usable), &usable) == 0;
  double load[1] = {-1};
  const char* omp_threads = std::getenv("OMP_NUM_THREADS");
  return {{"cpu_model", cpu_model()},
          {"logical_cpus", ::sysconf(_SC_NPROCESSORS_ONLN)},
          {"usable_cpus", affinity ? CPU_COUNT(&usable) : -1},
          {"omp_num_threads", omp_threads != nullptr ? nlohmann::json(omp_threads) : nlohmann::json(nullptr)},
          {"load_average_1m", ::getloadavg(load, 1) == 1 ? load[0] : -1.0}};
}

nlohmann::json context_block(const RunContext& context) {
  const double wall = std::chrono::duration<double>(context.end - context.start).count();
  return {
      {"schema_version", kResultSchemaVersion},
      {"gambench_version", GAMBENCH_VERSION_STRING},
      {"git_commit", git_commit()},
      {"git_dirty", git_dirty()},
      {"build_fingerprint", PluginRegistry::host_fingerprint()},
      {"host", host_name()},
      {"machine", machine_block()},
      {"command", context.command},
      {"start_time", iso8601_utc(context.start)},
      {"end_time", iso8601_utc(context.end)},
      {"wall_seconds", wall},
      {"config", context.config},
      {"seeds", context.seeds},
  };
}

nlohmann::json to_json(const ConfigValue& value) {
  return std::visit([](const auto& v) { return nlohmann::json(v); }, value);
}

nlohmann::json to_json(const Config& config) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& entry : config.entries()) out[entry.name] = to_json(entry.value);
  return out;
}

}  // namespace gambench::host
