// The episodes of a recorded experiment as its episodes.jsonl holds them, one record a
// line: what the results summary and the row comparison read.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

namespace gambench::host {

// The fields that pair an episode across rows, and its outcome.
struct RecordedEpisode {
  std::string variant, task, shift;
  std::int64_t training_seed = 0;
  std::uint64_t noise_seed = 0, index = 0;
  bool success = false;
  const nlohmann::json& record;  // the whole line, for the fields only some readers use
};

// Calls `visit` with each record of `episodes_file`, in file order, skipping blank
// lines. Throws std::runtime_error naming the file, and FILE:LINE for a line that is
// not an episode record (not JSON, or without variant, training_seed, task, seed,
// index or success).
void for_each_recorded_episode(const std::filesystem::path& episodes_file,
                               const std::function<void(const RecordedEpisode&)>& visit);

}  // namespace gambench::host
