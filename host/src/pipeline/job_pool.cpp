#include "pipeline/job_pool.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstring>
#include <deque>
#include <fcntl.h>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <stdexcept>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <thread>
#include <sstream>
#include <unistd.h>

#include "evaluation/episode_watch.hpp"
#include "files/run_metadata.hpp"

namespace gambench::host {
namespace {

// Set by SIGINT/SIGTERM while jobs run: the pool stops its children, then the signal
// takes its default course, so killing `gambench run` never leaves cells running.
volatile std::sig_atomic_t g_signal = 0;
void remember_signal(int signal) { g_signal = signal; }

pid_t start(const Job& job) {
  std::filesystem::create_directories(job.log.parent_path());
  // Formatted before fork: the child only makes async-signal-safe calls until exec.
  const std::string banner = "== " + job.name + ": " + iso8601_utc(std::chrono::system_clock::now()) + " ==\n";
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed for job " + job.name);
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl took effect
    // Appended: a log keeps every attempt at the job, e.g. of two runs over one cache.
    const int fd = ::open(job.log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      [[maybe_unused]] const ssize_t written = ::write(fd, banner.data(), banner.size());
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::close(fd);
    }
    std::vector<char*> argv;
    for (const auto& a : job.argv) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

}  // namespace

std::vector<JobResult> run_jobs(const std::vector<Job>& jobs, int parallel, const JobStatus& status) {
  std::deque<const Job*> waiting;
  for (const auto& job : jobs) waiting.push_back(&job);
  struct Running {
    const Job* job;
    std::chrono::steady_clock::time_point start;
    bool timed_out = false;
    std::chrono::steady_clock::time_point kill_at{};
  };
  std::map<pid_t, Running> running;
  std::vector<JobResult> finished;
  auto report = [&] {
    if (!status) return;
    std::vector<std::string> names;
    for (const auto& [pid, r] : running) names.push_back(r.job->name);
    status(finished, names);
  };
  auto last_report = std::chrono::steady_clock::now();
  struct sigaction handler {}, old_int {}, old_term {};
  handler.sa_handler = remember_signal;
  sigemptyset(&handler.sa_mask);
  ::sigaction(SIGINT, &handler, &old_int);
  ::sigaction(SIGTERM, &handler, &old_term);
  g_signal = 0;
  while (!waiting.empty() || !running.empty()) {
    if (g_signal != 0) {
      for (const auto& [child, r] : running) ::kill(child, SIGTERM);
      for (const auto& [child, r] : running) ::waitpid(child, nullptr, 0);
      ::sigaction(SIGINT, &old_int, nullptr);
      ::sigaction(SIGTERM, &old_term, nullptr);
      ::raise(g_signal);
      throw std::runtime_error("interrupted");
    }
    bool changed = false;
    while (!waiting.empty() && static_cast<int>(running.size()) < std::max(parallel, 1)) {
      const Job* job = waiting.front();
      waiting.pop_front();
      running[start(*job)] = {job, std::chrono::steady_clock::now()};
      changed = true;
    }
    int wstatus = 0;
    const pid_t pid = ::waitpid(-1, &wstatus, WNOHANG);
    if (pid > 0 && running.contains(pid)) {
      const Running r = running[pid];
      running.erase(pid);
      const int code = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : WIFSIGNALED(wstatus) ? -WTERMSIG(wstatus) : 1;
      finished.push_back({r.job->name, code,
                          std::chrono::duration<double>(std::chrono::steady_clock::now() - r.start).count(),
                          r.timed_out});
      changed = true;
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    // Over its limit: asked to stop, then killed if it does not within a grace period.
    const auto now = std::chrono::steady_clock::now();
    for (auto& [child, r] : running) {
      const double limit = r.job->time_limit_seconds;
      if (limit <= 0) continue;
      if (!r.timed_out && std::chrono::duration<double>(now - r.start).count() > limit) {
        r.timed_out = true;
        r.kill_at = now + std::chrono::seconds(10);
        ::kill(child, SIGTERM);
      } else if (r.timed_out && now > r.kill_at) {
        ::kill(child, SIGKILL);
      }
    }
    if (changed || std::chrono::steady_clock::now() - last_report > std::chrono::seconds(10)) {
      report();
      last_report = std::chrono::steady_clock::now();
    }
  }
  ::sigaction(SIGINT, &old_int, nullptr);
  ::sigaction(SIGTERM, &old_term, nullptr);
  return finished;
}

std::string describe_failure(const JobResult& result, const Job& job) {
  if (result.timed_out) {
    std::ostringstream limit;
    limit << job.time_limit_seconds;
    return "exceeded its time limit of " + limit.str() + " s and was killed";
  }
  if (result.exit_code < 0) {
    const int signal = -result.exit_code;
    return "died of " + signal_name(signal) + " (" + strsignal(signal) + ")";
  }
  if (result.exit_code == kExitTimedOut) return "stopped by its watchdog (exit " + std::to_string(kExitTimedOut) + ")";
  return "exit " + std::to_string(result.exit_code);
}

std::string progress_of(const std::filesystem::path& log) {
  std::ifstream in(log, std::ios::binary | std::ios::ate);
  if (!in) return {};
  // Only the end of the file: a log grows to thousands of lines.
  const std::streamoff size = in.tellg(), window = 4096;
  in.seekg(std::max<std::streamoff>(0, size - window));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  const auto line_break = text.find_last_of("\n\r");
  const std::string line = line_break == std::string::npos ? text : text.substr(line_break + 1);
  static const std::regex report(R"(^(\S+) (\d+)/(\d+)\b.*?(, eta [^,|]+)?$)");
  std::smatch m;
  if (!std::regex_match(line, m, report)) return {};
  return m[1].str() + " " + m[2].str() + "/" + m[3].str() + m[4].str();
}

std::string tail_of(const std::filesystem::path& file, int lines) {
  std::ifstream in(file);
  std::deque<std::string> last;
  for (std::string line; std::getline(in, line);) {
    last.push_back(line);
    if (static_cast<int>(last.size()) > lines) last.pop_front();
  }
  std::string out;
  for (const auto& line : last) out += "    " + line + "\n";
  return out;
}

}  // namespace gambench::host
