// Child processes run N at a time: a job that crashes or fails fails alone, and its
// output goes to its own log file.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace gambench::host {

struct Job {
  std::string name;                // shown in progress, e.g. "gam/seed0"
  std::vector<std::string> argv;   // argv[0] is the executable path
  std::filesystem::path log;       // stdout and stderr of the child, appended to
  double time_limit_seconds = 0;   // killed when it runs longer (0: no limit)
};

// Where a job's child publishes its progress (GAMBENCH_PROGRESS_FILE): beside its log.
std::filesystem::path progress_file_of(const Job& job);

struct JobResult {
  std::string name;
  int exit_code = 0;    // -signal when killed by a signal
  double seconds = 0;
  bool timed_out = false;  // killed by the pool for exceeding its time limit
  bool ok() const { return exit_code == 0; }
};

// "exit 3", "killed by SIGSEGV", "exceeded its time limit of 60 s and was killed".
std::string describe_failure(const JobResult& result, const Job& job);

using JobStatus =
    std::function<void(const std::vector<JobResult>& finished, const std::vector<std::string>& running)>;

// Runs every job with at most `parallel` at once. Children die with the pool's
// process, even by SIGKILL (PR_SET_PDEATHSIG), so no job outlives the run that
// started it. `status` is called whenever a job starts or ends and every few seconds,
// with the finished results and running names.
std::vector<JobResult> run_jobs(const std::vector<Job>& jobs, int parallel, const JobStatus& status);

// Where a running job is, from the report its child published last: "policy
// 1400/3000, eta 1463 s". Empty before the first report, or when the file holds none.
std::string progress_of(const Job& job);

// The last `lines` lines of a text file (for a failed job's log).
std::string tail_of(const std::filesystem::path& file, int lines);

}  // namespace gambench::host
