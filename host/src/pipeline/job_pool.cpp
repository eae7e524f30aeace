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
#include <stdexcept>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <thread>
#include <sstream>
#include <string_view>
#include <unistd.h>

#include "evaluation/episode_watch.hpp"
#include "files/run_metadata.hpp"
#include "process/progress_channel.hpp"

namespace gambench::host {
namespace {

// Set by SIGINT/SIGTERM while jobs run: the pool stops its children, then the signal
// takes its default course, so killing `gambench run` never leaves cells running.
volatile std::sig_atomic_t g_signal = 0;
void remember_signal(int signal) { g_signal = signal; }

// This process's environment with the job's progress file named in it.
std::vector<std::string> child_environment(const Job& job) {
  const std::string prefix = std::string(kProgressFileVariable) + "=";
  std::vector<std::string> variables;
  for (char** variable = ::environ; *variable != nullptr; ++variable) {
    if (std::string_view(*variable).substr(0, prefix.size()) != prefix) variables.emplace_back(*variable);
  }
  variables.push_back(prefix + progress_file_of(job).string());
  return variables;
}

pid_t start(const Job& job) {
  std::filesystem::create_directories(job.log.parent_path());
  std::error_code ignored;
  std::filesystem::remove(progress_file_of(job), ignored);  // an earlier attempt's last report
  // Formatted before fork: the child only makes async-signal-safe calls until exec.
  const std::string banner = "== " + job.name + ": " + iso8601_utc(std::chrono::system_clock::now()) + " ==\n";
  const std::vector<std::string> environment = child_environment(job);
  std::vector<char*> argv, envp;
  for (const auto& a : job.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  for (const auto& v : environment) envp.push_back(const_cast<char*>(v.c_str()));
  envp.push_back(nullptr);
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
    ::execve(argv[0], argv.data(), envp.data());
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

std::filesystem::path progress_file_of(const Job& job) { return job.log.string() + ".progress.json"; }

std::string progress_of(const Job& job) {
  const auto report = read_progress_file(progress_file_of(job));
  return report ? describe_progress(*report) : "";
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
