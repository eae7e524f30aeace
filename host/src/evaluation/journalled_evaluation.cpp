#include "evaluation/journalled_evaluation.hpp"

namespace gambench::host {
namespace {

std::optional<EpisodeJournal> open_journal(const JournalSettings& settings) {
  if (settings.path.empty()) return std::nullopt;
  return std::optional<EpisodeJournal>(std::in_place, settings.path, settings.header, settings.resume);
}

std::string crash_note(const JournalSettings& settings) {
  if (settings.path.empty()) return settings.without_journal;
  return "the finished episodes are in " + settings.path.string() + "; " + settings.how_to_continue;
}

}  // namespace

JournalledEvaluation::JournalledEvaluation(const JournalSettings& settings, const TimeLimits& limits)
    : journal_(open_journal(settings)), watch_(limits, crash_note(settings)) {}

std::vector<EpisodeRecord> JournalledEvaluation::run(const PluginRegistry& plugins, Policy& policy,
                                                     const EvaluationRequest& request,
                                                     const EvaluationStepObserver& on_step) {
  EvaluationSafeguards safeguards;
  safeguards.watch = &watch_;
  if (journal_) {
    safeguards.journal = &*journal_;
    safeguards.finished = journal_->finished();
  }
  return evaluate_policy(plugins, policy, request, episode_counter_on_stderr(), on_step, safeguards);
}

void JournalledEvaluation::remove_journal() {
  if (journal_) journal_->remove();
}

}  // namespace gambench::host
