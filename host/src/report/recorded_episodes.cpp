#include "report/recorded_episodes.hpp"

#include <algorithm>
#include <optional>
#include <string_view>
#include <stdexcept>

#include "files/gzip_file.hpp"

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

std::filesystem::path episodes_file_of(const std::filesystem::path& results_dir) {
  const std::filesystem::path compressed = results_dir / kEpisodesFile, plain = results_dir / kPlainEpisodesFile;
  return !std::filesystem::exists(compressed) && std::filesystem::exists(plain) ? plain : compressed;
}

void write_recorded_episodes(const std::filesystem::path& results_dir, std::string_view jsonl) {
  write_gzip_file_atomically(results_dir / kEpisodesFile, jsonl);
  std::filesystem::remove(results_dir / kPlainEpisodesFile);
}

void for_each_recorded_episode(const std::filesystem::path& episodes_file,
                               const std::function<void(const RecordedEpisode&)>& visit) {
  const std::string text = read_gzip_file(episodes_file);
  std::size_t number = 0;
  for (std::size_t start = 0; start < text.size(); ++number) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view line(text.data() + start, end - start);
    start = end + 1;
    if (line.empty()) continue;
    const json record = json::parse(line, nullptr, false);
    const std::optional<RecordedEpisode> episode = episode_of(record);
    if (!episode) {
      throw std::runtime_error(episodes_file.string() + ":" + std::to_string(number + 1) + ": not an episode record");
    }
    visit(*episode);
  }
}

}  // namespace gambench::host
