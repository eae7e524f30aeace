// Finished evaluation episodes streamed to a JSON-lines file as each ends, so a crash,
// a hang or a kill loses no episode, and a rerun continues where the last one stopped.
//
// Line 1: {"header": {...}} says which evaluation the file belongs to (policy,
// checkpoint, tasks, seeds, shifts); then one line per finished episode:
// {"episode": {...}} as in a result file, or {"crashed": {"task", "spec", "signal",
// "call"}} written by the crash report of the episode that took the process down.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "evaluation/episode_record.hpp"
#include "evaluation/episode_watch.hpp"

namespace gambench::host {

class EpisodeJournal final {
 public:
  // Opens `path` for appending, creating it with `header` as its first line. When the
  // file exists: with `resume` its header must equal `header` (else ConfigErrors naming
  // the first field that differs) and its episodes become finished(); without `resume`,
  // ConfigErrors saying how many episodes it holds and that --resume continues them.
  EpisodeJournal(std::filesystem::path path, nlohmann::json header, bool resume);
  ~EpisodeJournal();
  EpisodeJournal(const EpisodeJournal&) = delete;
  EpisodeJournal& operator=(const EpisodeJournal&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // Episodes of an earlier run (crashed ones as errors naming the signal and call).
  const std::vector<EpisodeRecord>& finished() const { return finished_; }

  // One finished episode, written through to the file before this returns.
  void append(const EpisodeRecord& record);

  // The crash report's line for an episode of `task` (fills the journal fields).
  void prepare_crash_line(WatchedEpisode& episode, const EpisodeSpec& spec, const std::string& task) const;

  // Deletes the file: its episodes are in the final result now.
  void remove();

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::vector<EpisodeRecord> finished_;
  std::size_t appended_ = 0;  // episodes written since the file was opened
};

// The name an output is streamed under until it is complete, FILE.partial: an episode
// journal's, and an action trace's.
std::filesystem::path journal_path_for(const std::filesystem::path& output);

}  // namespace gambench::host
