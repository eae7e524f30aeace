#include "report/recorded_episodes.hpp"

#include <fstream>
#include <optional>
#include <stdexcept>

namespace gambench::host {
namespace {

using nlohmann::json;

// The record's pairing fields, or nullopt where one is missing or of the wrong type.
std::optional<RecordedEpisode> episode_of(const json& record) {
  if (record.is_discarded() || !record.is_object()) return std::nullopt;
  for (const char* field : {"variant", "training_seed", "task", "seed", "index", "success"}) {
    if (!record.contains(field)) return std::nullopt;
  }
  try {
    return RecordedEpisode{record.at("variant").get<std::string>(),       record.at("task").get<std::string>(),
                           record.value("shift", "none"),                 record.at("training_seed").get<std::int64_t>(),
                           record.at("seed").get<std::uint64_t>(),         record.at("index").get<std::uint64_t>(),
                           record.at("success").get<bool>(),              record};
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

}  // namespace

void for_each_recorded_episode(const std::filesystem::path& episodes_file,
                               const std::function<void(const RecordedEpisode&)>& visit) {
  std::ifstream in(episodes_file);
  if (!in) throw std::runtime_error(episodes_file.string() + ": cannot be read");
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const json record = json::parse(line, nullptr, false);
    const std::optional<RecordedEpisode> episode = episode_of(record);
    if (!episode) {
      throw std::runtime_error(episodes_file.string() + ":" + std::to_string(number) + ": not an episode record");
    }
    visit(*episode);
  }
}

}  // namespace gambench::host
