// An evaluation that survives its process, as `gambench eval --out` and every cell run
// it: each finished episode is written through to a journal beside the result, a rerun
// keeps the episodes of the one before, and a watch stops a hung or crashed episode
// with a note saying where the finished episodes are.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "evaluation/episode_journal.hpp"
#include "evaluation/episode_watch.hpp"
#include "evaluation/evaluation.hpp"

namespace gambench::host {

struct JournalSettings {
  std::filesystem::path path;    // empty: no journal; a crash loses the finished episodes
  nlohmann::json header;         // what an existing journal must match to be resumed
  bool resume = false;           // an existing journal is resumed (else it is an error)
  std::string how_to_continue;   // ends the crash note after where the episodes are
  std::string without_journal;   // the crash note when there is no journal
};

class JournalledEvaluation final {
 public:
  JournalledEvaluation(const JournalSettings& settings, const TimeLimits& limits);
  JournalledEvaluation(const JournalledEvaluation&) = delete;
  JournalledEvaluation& operator=(const JournalledEvaluation&) = delete;

  // Episodes an earlier run finished, which run() does not repeat; none without a journal.
  std::size_t finished_before() const { return journal_ ? journal_->finished().size() : 0; }
  const EpisodeJournal* journal() const { return journal_ ? &*journal_ : nullptr; }

  // Every episode of the request, the earlier run's included, in the request's order;
  // progress as "evaluate N/M episodes" on stderr.
  std::vector<EpisodeRecord> run(const PluginRegistry& plugins, Policy& policy, const EvaluationRequest& request,
                                 const EvaluationStepObserver& on_step = {});

  // After the caller has written its result: the journal's episodes are in it now.
  void remove_journal();

 private:
  std::optional<EpisodeJournal> journal_;
  EpisodeWatch watch_;
};

}  // namespace gambench::host
