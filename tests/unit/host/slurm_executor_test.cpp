// The Slurm executor's pure parts: the batch script it submits and how it reads
// squeue and scontrol. (A real cluster runs in tests/integration/slurm_pipeline.sh.)
#include "pipeline/slurm_executor.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

namespace gambench::host {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

namespace fs = std::filesystem;

TEST(ShellQuote, SurvivesQuotesAndSpaces) {
  EXPECT_EQ(shell_quote("plain"), "'plain'");
  EXPECT_EQ(shell_quote("it's a b"), "'it'\\''s a b'");
}

// The script, run by bash with SLURM_ARRAY_TASK_ID set, must execute exactly the
// task's argv, with every word intact.
TEST(SlurmArrayScript, EachTaskRunsItsOwnCommandWordForWord) {
  const fs::path dir = fs::temp_directory_path() / ("gambench_slurm_script_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::vector<std::vector<std::string>> commands = {
      {"printf", "%s|", "first", "two words"}, {"printf", "%s|", "it's", "$HOME", "*"}};
  SlurmSettings settings;
  settings.partition = "gpu";
  settings.cpus = 4;
  settings.time = "01:00:00";
  const std::string script = slurm_array_script(commands, settings, "gambench-x-cells", dir / "x-%A_%a.log");
  EXPECT_THAT(script, HasSubstr("#SBATCH --array=0-1\n")) << script;
  EXPECT_THAT(script, HasSubstr("#SBATCH --job-name=gambench-x-cells\n"));
  EXPECT_THAT(script, HasSubstr("#SBATCH --output=" + (dir / "x-%A_%a.log").string() + "\n"));
  EXPECT_THAT(script, HasSubstr("#SBATCH --partition=gpu\n"));
  EXPECT_THAT(script, HasSubstr("#SBATCH --cpus-per-task=4\n"));
  EXPECT_THAT(script, HasSubstr("#SBATCH --time=01:00:00\n"));
  EXPECT_THAT(script, Not(HasSubstr("--mem")));  // unset: the cluster's default
  std::ofstream(dir / "job.sh") << script;
  auto run_task = [&](int task) {
    const std::string command = "SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " bash " + (dir / "job.sh").string();
    FILE* pipe = ::popen(command.c_str(), "r");
    std::string out;
    char buffer[256];
    while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) out += buffer;
    const int status = ::pclose(pipe);
    return std::pair{WEXITSTATUS(status), out};
  };
  EXPECT_EQ(run_task(0), (std::pair{0, std::string("first|two words|")}));
  EXPECT_EQ(run_task(1), (std::pair{0, std::string("it's|$HOME|*|")}));
  EXPECT_EQ(run_task(2).first, 2);  // no such task
  fs::remove_all(dir);
  EXPECT_THROW(slurm_array_script({}, settings, "x", "x.log"), std::invalid_argument);
}

TEST(Squeue, ListsTheTasksOfTheJobStillQueuedOrRunning) {
  const auto tasks = parse_squeue("41_0 RUNNING\n41_3 PENDING\n42_1 RUNNING\nnoise\n", "41");
  ASSERT_EQ(tasks.size(), 2u);
  EXPECT_EQ(tasks.at(0), "RUNNING");
  EXPECT_EQ(tasks.at(3), "PENDING");
  EXPECT_TRUE(parse_squeue("", "41").empty());
}

TEST(Scontrol, ReadsEachArrayTasksStateAndExitCode) {
  const std::string output =
      "JobId=7 ArrayJobId=5 ArrayTaskId=2 JobName=g UserId=root(0) JobState=FAILED Reason=NonZeroExitCode "
      "ExitCode=1:0 RunTime=00:00:03\n"
      "JobId=6 ArrayJobId=5 ArrayTaskId=1 JobName=g JobState=COMPLETED Reason=None ExitCode=0:0\n"
      "JobId=5 ArrayJobId=5 ArrayTaskId=0 JobName=g JobState=CANCELLED Reason=None ExitCode=0:15\n";
  const auto tasks = parse_scontrol_jobs(output);
  ASSERT_EQ(tasks.size(), 3u);
  EXPECT_EQ(tasks.at(2).state, "FAILED");
  EXPECT_EQ(tasks.at(2).exit_code, "1:0");
  EXPECT_EQ(tasks.at(1).state, "COMPLETED");
  EXPECT_EQ(tasks.at(0).exit_code, "0:15");
  // A pending remainder is printed as a range, which names no single task.
  EXPECT_TRUE(parse_scontrol_jobs("JobId=9 ArrayJobId=9 ArrayTaskId=3-5 JobState=PENDING ExitCode=0:0\n").empty());
}

}  // namespace
}  // namespace gambench::host
