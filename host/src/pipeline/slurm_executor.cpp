#include "pipeline/slurm_executor.hpp"

#include <chrono>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <unistd.h>

#include <gambench/atomic_write.hpp>
#include "files/file_lock.hpp"
#include "files/run_metadata.hpp"
#include "process/subprocess.hpp"

namespace gambench::host {
namespace {

namespace fs = std::filesystem;

std::string joined(const std::vector<std::string>& argv) {
  std::string text;
  for (const auto& a : argv) text += (text.empty() ? "" : " ") + a;
  return text;
}

// The log of array task `task` from a pattern with %A (job id) and %a (task index).
fs::path task_log(const fs::path& pattern, const std::string& job_id, int task) {
  std::string text = pattern.string();
  for (auto at = text.find("%A"); at != std::string::npos; at = text.find("%A")) text.replace(at, 2, job_id);
  for (auto at = text.find("%a"); at != std::string::npos; at = text.find("%a")) text.replace(at, 2, std::to_string(task));
  return text;
}

std::string timestamp() {
  std::string text = iso8601_utc(std::chrono::system_clock::now());
  for (char& c : text) {
    if (c == ':') c = '-';
  }
  return text;
}

}  // namespace

std::string shell_quote(const std::string& word) {
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::string slurm_array_script(const std::vector<std::vector<std::string>>& commands, const SlurmSettings& settings,
                               const std::string& job_name, const fs::path& log_pattern) {
  if (commands.empty()) throw std::invalid_argument("slurm_array_script: no commands");
  std::ostringstream out;
  out << "#!/bin/bash\n"
      << "#SBATCH --job-name=" << job_name << "\n"
      << "#SBATCH --array=0-" << commands.size() - 1 << "\n"
      << "#SBATCH --output=" << log_pattern.string() << "\n";
  if (!settings.partition.empty()) out << "#SBATCH --partition=" << settings.partition << "\n";
  if (!settings.time.empty()) out << "#SBATCH --time=" << settings.time << "\n";
  if (settings.cpus > 0) out << "#SBATCH --cpus-per-task=" << settings.cpus << "\n";
  if (!settings.mem.empty()) out << "#SBATCH --mem=" << settings.mem << "\n";
  out << "# Written by gambench run --executor slurm: array task i runs the i-th command.\n"
      << "set -euo pipefail\n"
      << "case \"$SLURM_ARRAY_TASK_ID\" in\n";
  for (std::size_t i = 0; i < commands.size(); ++i) {
    out << "  " << i << ") exec";
    for (const auto& word : commands[i]) out << " " << shell_quote(word);
    out << " ;;\n";
  }
  out << "esac\n"
      << "echo \"gambench: no command for array task $SLURM_ARRAY_TASK_ID\" >&2\n"
      << "exit 2\n";
  return out.str();
}

std::map<int, std::string> parse_squeue(const std::string& output, const std::string& job_id) {
  std::map<int, std::string> tasks;
  const std::regex line(R"(^\s*(\d+)_(\d+)\s+(\S+)\s*$)");
  std::istringstream in(output);
  for (std::string text; std::getline(in, text);) {
    std::smatch m;
    if (std::regex_match(text, m, line) && m[1].str() == job_id) tasks[std::stoi(m[2].str())] = m[3].str();
  }
  return tasks;
}

std::map<int, SlurmTaskState> parse_scontrol_jobs(const std::string& output) {
  std::map<int, SlurmTaskState> tasks;
  std::istringstream in(output);
  for (std::string text; std::getline(in, text);) {
    std::map<std::string, std::string> fields;
    std::istringstream words(text);
    for (std::string word; words >> word;) {
      const auto eq = word.find('=');
      if (eq != std::string::npos) fields[word.substr(0, eq)] = word.substr(eq + 1);
    }
    if (!fields.contains("ArrayTaskId") || fields["ArrayTaskId"].find_first_not_of("0123456789") != std::string::npos) {
      continue;
    }
    tasks[std::stoi(fields["ArrayTaskId"])] = {fields["JobState"], fields["ExitCode"]};
  }
  return tasks;
}

SlurmExecutor::Array SlurmExecutor::submit(const PipelinePlan& plan, const std::string& what,
                                           const std::vector<std::vector<std::string>>& commands) {
  const fs::path folder = plan.cache / "slurm";
  fs::create_directories(folder);
  const std::string stem = plan.experiment.name + "-" + what + "-" + timestamp();
  Array array;
  array.log_pattern = folder / (stem + "-%A_%a.log");
  const fs::path script = folder / (stem + ".sh");
  write_file_atomically(script, slurm_array_script(commands, settings_, "gambench-" + plan.experiment.name + "-" + what,
                                                   array.log_pattern));
  std::vector<std::string> sbatch{"sbatch", "--parsable"};
  sbatch.insert(sbatch.end(), settings_.sbatch_args.begin(), settings_.sbatch_args.end());
  sbatch.push_back(script.string());
  const ProcessOutput submitted = run_program(sbatch);
  if (submitted.exit_code != 0) {
    throw std::runtime_error(joined(sbatch) + " failed (exit " + std::to_string(submitted.exit_code) +
                             "): " + submitted.err + submitted.out +
                             (submitted.exit_code == 127 ? " (is Slurm installed and sbatch on PATH?)" : ""));
  }
  // --parsable prints "jobid" or "jobid;cluster".
  array.job_id = submitted.out.substr(0, submitted.out.find_first_of(";\n"));
  if (array.job_id.empty() || array.job_id.find_first_not_of("0123456789") != std::string::npos) {
    throw std::runtime_error(joined(sbatch) + " printed no job id: '" + submitted.out + "'");
  }
  std::cerr << "submitted Slurm job " << array.job_id << ": " << commands.size() << " " << what << " task(s), script "
            << script.string() << "\n";
  return array;
}

void SlurmExecutor::wait(const Array& array, std::size_t units, const std::function<std::size_t()>& done,
                         const std::string& what) {
  const bool tty = isatty(STDERR_FILENO);
  std::string last;
  auto last_print = std::chrono::steady_clock::now();
  int unreachable = 0;
  for (;;) {
    const ProcessOutput queue = run_program({"squeue", "-h", "-r", "-j", array.job_id, "-o", "%i %T"});
    std::map<int, std::string> tasks;
    if (queue.exit_code == 0) {
      unreachable = 0;
      tasks = parse_squeue(queue.out, array.job_id);
    } else if (queue.err.find("Invalid job id") == std::string::npos) {
      // The controller may be briefly unreachable; a persistent failure is an error.
      if (++unreachable >= 30) throw std::runtime_error("squeue keeps failing: " + queue.err);
    }
    std::size_t running = 0, pending = 0;
    for (const auto& [task, state] : tasks) (state == "RUNNING" ? running : pending) += 1;
    const std::string line = what + " " + std::to_string(done()) + "/" + std::to_string(units) + " done, " +
                             std::to_string(running) + " running, " + std::to_string(pending) + " pending (Slurm job " +
                             array.job_id + ")";
    const bool changed = line != last;
    if (changed || std::chrono::steady_clock::now() - last_print > std::chrono::seconds(60)) {
      std::cerr << (tty ? "\r" : "") << line << (tty ? "\033[K" : "\n") << std::flush;
      last = line;
      last_print = std::chrono::steady_clock::now();
    }
    if (queue.exit_code == 0 || queue.err.find("Invalid job id") != std::string::npos) {
      if (tasks.empty()) break;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(poll_seconds_));
  }
  if (tty) std::cerr << "\n";
}

std::vector<FailedWork> SlurmExecutor::failures(const Array& array,
                                                const std::vector<std::pair<int, std::string>>& missing) {
  std::vector<FailedWork> failed;
  if (missing.empty()) return failed;
  const ProcessOutput shown = run_program({"scontrol", "-o", "show", "job", array.job_id});
  const auto states = shown.exit_code == 0 ? parse_scontrol_jobs(shown.out) : std::map<int, SlurmTaskState>{};
  for (const auto& [task, name] : missing) {
    std::string how = "Slurm job " + array.job_id + "_" + std::to_string(task);
    if (const auto found = states.find(task); found != states.end()) {
      how += " " + found->second.state + " (exit " + found->second.exit_code + ")";
    } else {
      how += " ended without its result (state no longer known to scontrol)";
    }
    failed.push_back({name, how, task_log(array.log_pattern, array.job_id, task)});
  }
  return failed;
}

ExecutionResult SlurmExecutor::collect_demos(const PipelinePlan& plan, const std::vector<const DemoSet*>& demos) {
  std::vector<std::vector<std::string>> commands;
  for (const DemoSet* set : demos) {
    // Under the set's lock, as a local run takes it: two drivers never collect it twice.
    std::vector<std::string> argv{"flock", FileLock::lock_path_for(set->path).string()};
    const auto collect = invocation_.collect_argv(plan, *set);
    argv.insert(argv.end(), collect.begin(), collect.end());
    commands.push_back(std::move(argv));
  }
  fs::create_directories(plan.cache / "demos");
  const Array array = submit(plan, "demos", commands);
  wait(array, demos.size(), [&] {
    std::size_t n = 0;
    for (const DemoSet* set : demos) n += fs::exists(set->path);
    return n;
  }, "demo sets");
  std::vector<std::pair<int, std::string>> missing;
  for (std::size_t i = 0; i < demos.size(); ++i) {
    if (!fs::exists(demos[i]->path)) missing.emplace_back(static_cast<int>(i), "collect " + demos[i]->task);
  }
  return {failures(array, missing), false};
}

ExecutionResult SlurmExecutor::run_cells(const PipelinePlan& plan, const std::vector<const CellPlan*>& cells) {
  std::vector<std::vector<std::string>> commands;
  for (const CellPlan* cell : cells) commands.push_back(invocation_.cell_argv(plan, *cell));
  const Array array = submit(plan, "cells", commands);
  if (detach_) {
    std::cerr << "detached: follow it with squeue -j " << array.job_id
              << "; when it has finished, 'gambench run ... --from-cache' (the same options) writes the tables\n";
    return {{}, true};
  }
  const std::size_t finished_before = plan.cells.size() - cells.size();
  wait(array, plan.cells.size(), [&] {
    std::size_t n = finished_before;
    for (const CellPlan* cell : cells) n += fs::exists(cell->result);
    return n;
  }, "cells");
  std::vector<std::pair<int, std::string>> missing;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (!fs::exists(cells[i]->result)) missing.emplace_back(static_cast<int>(i), cells[i]->name());
  }
  return {failures(array, missing), false};
}

}  // namespace gambench::host
