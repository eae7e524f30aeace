// Child processes: a program run (no shell) with what it prints captured, for the
// scheduler's own commands (sbatch, squeue, scontrol), whose output the host parses;
// and a function run in a forked child, for work that may crash (a foreign file read
// by a library that does not fail cleanly).
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace gambench::host {

struct ProcessOutput {
  int exit_code = 0;  // 128 + N when signal N ended it; 127 when it could not be started
  int signal = 0;     // the signal that ended it, or 0
  std::string out;    // stdout
  std::string err;    // stderr
  bool timed_out = false;  // killed (SIGKILL) at its time limit
};

// argv[0] is looked up in PATH. Throws std::runtime_error if no process can be made.
ProcessOutput run_program(const std::vector<std::string>& argv);

// Runs `body` in a forked child, which ends with body's return value as its exit code
// (or dies of a signal). What body writes to the descriptor it is given comes back as
// `out`; `err` stays empty. With a `time_limit` (seconds, > 0) a child still running
// then is killed and `timed_out` set. Nothing when no child could be made.
std::optional<ProcessOutput> run_in_child(const std::function<int(int out_fd)>& body, double time_limit = 0);

}  // namespace gambench::host
