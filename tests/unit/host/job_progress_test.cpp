// What `gambench run` shows of a running cell: its log's latest progress report.
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>

#include "pipeline/job_pool.hpp"

namespace gambench::host {
namespace {

namespace fs = std::filesystem;

fs::path log_with(const std::string& name, const std::string& text) {
  const fs::path path = fs::temp_directory_path() / ("gambench_job_progress_" + name + ".log");
  std::ofstream(path) << text;
  return path;
}

TEST(JobProgress, TheLastReportGivesStageStepAndEta) {
  std::string text = "training gam on 200 demos (7924 steps) from 4 file(s)\n";
  for (int i = 0; i < 400; ++i) text += "tokenizer " + std::to_string(i) + "/1500 recon 0.06 | 11719 samples/s, eta 22 s\n";
  text += "policy 1400/3000 cls 3.86 reg 0.41 flow 0.37 vel 0.15 | 70 samples/s, eta 1463 s\n";
  EXPECT_EQ(progress_of(log_with("policy", text)), "policy 1400/3000, eta 1463 s");
  EXPECT_EQ(progress_of(log_with("evaluate", "evaluate 48/384 episodes, 0 successes\n")), "evaluate 48/384");
}

TEST(JobProgress, AnythingElseGivesNothing) {
  EXPECT_EQ(progress_of(log_with("other", "policy 10/20 x\nwrote /tmp/cell.json\n")), "");
  EXPECT_EQ(progress_of(log_with("empty", "")), "");
  EXPECT_EQ(progress_of(fs::temp_directory_path() / "gambench_job_progress_missing.log"), "");
}

}  // namespace
}  // namespace gambench::host
