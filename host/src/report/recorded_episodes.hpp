// The episodes of a recorded experiment as its episodes.jsonl.gz holds them, one JSON
// record a line: what `gambench report` writes and the results summary and the row
// comparison read.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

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

// The file of a results folder that holds its episodes, gzip-compressed.
inline constexpr const char* kEpisodesFile = "episodes.jsonl.gz";
// The uncompressed name folders written before the compression used; still read.
inline constexpr const char* kPlainEpisodesFile = "episodes.jsonl";

// `results_dir`'s episodes file: episodes.jsonl.gz, or an older folder's episodes.jsonl
// when only that exists; episodes.jsonl.gz when neither does (for the error message).
std::filesystem::path episodes_file_of(const std::filesystem::path& results_dir);

// Writes `jsonl` (one record a line) as `results_dir`'s episodes file, all or nothing,
// and removes an older uncompressed copy so that one file holds the episodes.
void write_recorded_episodes(const std::filesystem::path& results_dir, std::string_view jsonl);

// Calls `visit` with each record of `episodes_file` (gzip or plain), in file order,
// skipping blank lines. Throws std::runtime_error naming the file, and FILE:LINE for a line that is
// not an episode record (not JSON, or without variant, training_seed, task, seed,
// index or success).
void for_each_recorded_episode(const std::filesystem::path& episodes_file,
                               const std::function<void(const RecordedEpisode&)>& visit);

}  // namespace gambench::host
