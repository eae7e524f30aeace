// Runs a program (no shell) and captures what it prints: for the scheduler's own
// commands (sbatch, squeue, scontrol), whose output the host parses.
#pragma once

#include <string>
#include <vector>

namespace gambench::host {

struct ProcessOutput {
  int exit_code = 0;  // 128 + N when signal N ended it; 127 when it could not be started
  std::string out;    // stdout
  std::string err;    // stderr
};

// argv[0] is looked up in PATH. Throws std::runtime_error if no process can be made.
ProcessOutput run_program(const std::vector<std::string>& argv);

}  // namespace gambench::host
