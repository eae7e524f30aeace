// A watchdog over the plugin calls of evaluation episodes, and the report a crashing
// plugin leaves behind. A plugin that hangs cannot be cancelled from its own thread, and
// one that segfaults takes the process with it; either way the host names the episode
// and the call, keeps what is finished, and ends the process with a clear status.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "evaluation/rollout.hpp"
#include "process/time_limits.hpp"

namespace gambench::host {

// Exit status of a process the watchdog ended (as timeout(1) uses).
inline constexpr int kExitTimedOut = 124;

// What the watchdog and the crash report need to know of the episode being run.
struct WatchedEpisode {
  std::string description;  // "episode 5 (put_carrot grid 5, noise seed 0, shift none)"
  // The crash report's journal line is head + signal name + middle + call + tail,
  // written to journal_fd (when >= 0) from the signal handler, which cannot format.
  int journal_fd = -1;
  std::string crash_line_head, crash_line_middle, crash_line_tail;
  // Called from the watchdog thread when a limit is exceeded, with the reason; the
  // process then ends with kExitTimedOut.
  std::function<void(const std::string& reason)> on_timeout;
};

// One per process at a time: it owns the fatal-signal handlers while it lives.
class EpisodeWatch final : public PluginCallMonitor {
 public:
  // `crash_note` ends the crash message, e.g. where the finished episodes are.
  EpisodeWatch(TimeLimits limits, std::string crash_note);
  ~EpisodeWatch() override;
  EpisodeWatch(const EpisodeWatch&) = delete;
  EpisodeWatch& operator=(const EpisodeWatch&) = delete;

  void begin(WatchedEpisode episode);
  void end();
  void enter(const char* call) override;
  void leave() override;

  // For the signal handler: writes the crash message and journal line (async-signal-safe).
  void report_crash(int signal) const noexcept;

 private:
  void watch();
  struct CrashText {
    std::string message_head;  // "gambench: <episode> crashed with "
    int journal_fd = -1;
    std::string line_head, line_middle, line_tail;
  };

  TimeLimits limits_;
  std::string crash_note_;
  std::mutex mutex_;
  std::condition_variable changed_;
  bool stopping_ = false;
  WatchedEpisode episode_;
  bool in_episode_ = false;
  std::chrono::steady_clock::time_point episode_deadline_, call_deadline_;
  std::atomic<const char*> call_{nullptr};
  // Two copies so the handler never reads one that begin() is rewriting.
  std::array<CrashText, 2> crash_text_;
  std::atomic<int> crash_slot_{-1};
  std::thread thread_;
};

// "SIGSEGV" for 11; "signal N" for a number without a name.
std::string signal_name(int signal);

}  // namespace gambench::host
