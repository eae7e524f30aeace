#include "evaluation/episode_watch.hpp"

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <gambench/atomic_write.hpp>
#include <sstream>
#include <unistd.h>

#include "process/subprocess.hpp"

namespace gambench::host {
namespace {

constexpr std::array<int, 5> kFatalSignals = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};

// How often the watchdog looks at a running episode: the precision of its limits.
constexpr std::chrono::milliseconds kPollInterval{200};

std::atomic<const EpisodeWatch*> g_active_watch{nullptr};
std::array<struct sigaction, kFatalSignals.size()> g_previous_actions{};
// A stack of its own, so a stack overflow in a plugin still gets its report.
alignas(16) char g_signal_stack[64 * 1024];

void write_text(int fd, const char* text) noexcept { (void)write_fully(fd, text, std::strlen(text)); }
void write_text(int fd, const std::string& text) noexcept { (void)write_fully(fd, text.data(), text.size()); }

void on_fatal_signal(int signal) {
  if (const EpisodeWatch* watch = g_active_watch.load()) watch->report_crash(signal);
  // SA_RESETHAND restored the default action: the process dies of the same signal, so
  // a parent sees what killed it.
  ::raise(signal);
}

std::string format_seconds(double seconds) {
  std::ostringstream out;
  out << seconds;
  return out.str();
}

}  // namespace

std::string signal_name(int signal) {
  const char* abbreviation = ::sigabbrev_np(signal);
  return abbreviation != nullptr ? std::string("SIG") + abbreviation : "signal " + std::to_string(signal);
}

EpisodeWatch::EpisodeWatch(TimeLimits limits, std::string crash_note)
    : limits_(limits), crash_note_(std::move(crash_note)) {
  const EpisodeWatch* expected = nullptr;
  if (!g_active_watch.compare_exchange_strong(expected, this)) {
    throw std::logic_error("EpisodeWatch: only one may be active in a process");
  }
  stack_t stack{};
  stack.ss_sp = g_signal_stack;
  stack.ss_size = sizeof(g_signal_stack);
  ::sigaltstack(&stack, nullptr);
  struct sigaction action {};
  action.sa_handler = on_fatal_signal;
  action.sa_flags = SA_RESETHAND | SA_NODEFER | SA_ONSTACK;
  sigemptyset(&action.sa_mask);
  for (std::size_t i = 0; i < kFatalSignals.size(); ++i) ::sigaction(kFatalSignals[i], &action, &g_previous_actions[i]);
  thread_ = std::thread([this] { watch(); });
}

EpisodeWatch::~EpisodeWatch() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  thread_.join();
  for (std::size_t i = 0; i < kFatalSignals.size(); ++i) ::sigaction(kFatalSignals[i], &g_previous_actions[i], nullptr);
  g_active_watch.store(nullptr);
}

void EpisodeWatch::begin(WatchedEpisode episode) {
  const int slot = crash_slot_.load() == 0 ? 1 : 0;
  CrashText& text = crash_text_[static_cast<std::size_t>(slot)];
  text.message_head = "gambench: " + episode.description + " crashed with ";
  text.journal_fd = episode.journal_fd;
  text.line_head = episode.crash_line_head;
  text.line_middle = episode.crash_line_middle;
  text.line_tail = episode.crash_line_tail;
  crash_slot_.store(slot);
  {
    const std::lock_guard lock(mutex_);
    episode_ = std::move(episode);
    in_episode_ = true;
    episode_deadline_ = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                               std::chrono::duration<double>(limits_.episode_seconds));
  }
  changed_.notify_all();
}

void EpisodeWatch::end() {
  {
    const std::lock_guard lock(mutex_);
    in_episode_ = false;
  }
  crash_slot_.store(-1);
  changed_.notify_all();
}

void EpisodeWatch::enter(const char* call) {
  // No wake-up: the watchdog looks again within kPollInterval, and a call is made
  // every action, so waking it each time would cost a context switch per step.
  const std::lock_guard lock(mutex_);
  call_deadline_ = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                          std::chrono::duration<double>(limits_.call_seconds));
  call_.store(call);
}

void EpisodeWatch::leave() {
  // Taking the lock matters: once the watchdog has fired it holds the lock until the
  // process ends, so a call that returns late cannot carry on.
  const std::lock_guard lock(mutex_);
  call_.store(nullptr);
}

void EpisodeWatch::watch() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    if (!in_episode_) {
      changed_.wait(lock);
      continue;
    }
    const char* call = call_.load();
    auto deadline = episode_deadline_;
    if (call != nullptr && call_deadline_ < deadline) deadline = call_deadline_;
    const auto now = std::chrono::steady_clock::now();
    if (now < deadline) {
      changed_.wait_until(lock, std::min(deadline, now + kPollInterval));
      continue;
    }
    const bool call_expired = call != nullptr && std::chrono::steady_clock::now() >= call_deadline_;
    const std::string reason =
        call_expired ? "timed out: " + std::string(call) + " ran longer than its limit of " +
                           format_seconds(limits_.call_seconds) + " s"
                     : "timed out: the episode ran longer than its limit of " +
                           format_seconds(limits_.episode_seconds) + " s" +
                           (call != nullptr ? " (in " + std::string(call) + ")" : std::string());
    std::cerr << "\ngambench: " << episode_.description << " " << reason << "\n" << std::flush;
    if (episode_.on_timeout) episode_.on_timeout(reason);
    std::fflush(nullptr);
    // The plugin's thread is stuck in the call and cannot be unwound: end the process.
    std::_Exit(kExitTimedOut);
  }
}

void EpisodeWatch::report_crash(int signal) const noexcept {
  const char* name = ::sigabbrev_np(signal);
  const char* call = call_.load();
  const int slot = crash_slot_.load();
  if (slot < 0) {
    write_text(STDERR_FILENO, "\ngambench: crashed with SIG");
    write_text(STDERR_FILENO, name != nullptr ? name : "?");
    write_text(STDERR_FILENO, " outside an episode\n");
    return;
  }
  const CrashText& text = crash_text_[static_cast<std::size_t>(slot)];
  write_text(STDERR_FILENO, "\n");
  write_text(STDERR_FILENO, text.message_head);
  write_text(STDERR_FILENO, "SIG");
  write_text(STDERR_FILENO, name != nullptr ? name : "?");
  write_text(STDERR_FILENO, " in ");
  write_text(STDERR_FILENO, call != nullptr ? call : "the host, between plugin calls");
  write_text(STDERR_FILENO, "; ");
  write_text(STDERR_FILENO, crash_note_);
  write_text(STDERR_FILENO, "\n");
  if (text.journal_fd >= 0) {
    write_text(text.journal_fd, text.line_head);
    write_text(text.journal_fd, "SIG");
    write_text(text.journal_fd, name != nullptr ? name : "?");
    write_text(text.journal_fd, text.line_middle);
    write_text(text.journal_fd, call != nullptr ? call : "host");
    write_text(text.journal_fd, text.line_tail);
  }
}

}  // namespace gambench::host
