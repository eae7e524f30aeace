// What `gambench run` shows of a running cell: the report its child published last,
// read as numbers from the file the pool names in the child's environment.
#include <filesystem>
#include <fstream>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pipeline/job_pool.hpp"
#include "process/progress_channel.hpp"

namespace gambench::host {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("gambench_job_progress_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(ProgressChannel, AReportRoundTripsThroughItsJson) {
  const ProgressReport report{"policy", 1400, 3000, 1463.0};
  EXPECT_EQ(parse_progress_report(progress_report_json(report)), report);
  const ProgressReport no_eta{"collect put_spoon", 0, 50};
  EXPECT_EQ(parse_progress_report(progress_report_json(no_eta)), no_eta);
}

TEST(ProgressChannel, WhatIsNotAReportGivesNothing) {
  EXPECT_EQ(parse_progress_report(""), std::nullopt);
  EXPECT_EQ(parse_progress_report("policy 1400/3000 | 70 samples/s, eta 1463 s"), std::nullopt);
  EXPECT_EQ(parse_progress_report(R"({"label": "policy", "done": -1, "total": 3})"), std::nullopt);
  EXPECT_EQ(parse_progress_report(R"({"label": 3, "done": 1, "total": 3})"), std::nullopt);
  EXPECT_EQ(read_progress_file(scratch("missing") / "none.json"), std::nullopt);
}

TEST(ProgressChannel, TheDescriptionGivesStageStepAndEtaWhenKnown) {
  EXPECT_EQ(describe_progress({"policy", 1400, 3000, 1462.6}), "policy 1400/3000, eta 1463 s");
  EXPECT_EQ(describe_progress({"evaluate", 48, 384, -1}), "evaluate 48/384");
}

TEST(ProgressChannel, ThePublisherWritesAtMostOnceAnIntervalAndAlwaysTheLast) {
  const fs::path file = scratch("throttle") / "progress.json";
  double now = 0;
  ProgressPublisher publisher(file, 1.0, [&] { return now; });
  publisher.publish({"policy", 1, 10});
  now = 0.5;
  publisher.publish({"policy", 2, 10});
  EXPECT_EQ(read_progress_file(file)->done, 1u);  // too soon after the first
  now = 1.5;
  publisher.publish({"policy", 3, 10});
  EXPECT_EQ(read_progress_file(file)->done, 3u);
  now = 1.6;
  publisher.publish({"policy", 10, 10});
  EXPECT_EQ(read_progress_file(file)->done, 10u);  // the last item, however soon
}

TEST(ProgressChannel, APublisherWhoseFolderCannotBeMadeDropsReportsQuietly) {
  const fs::path blocker = scratch("blocked") / "a_file";
  std::ofstream(blocker) << "x";
  ProgressPublisher publisher(blocker / "progress.json");
  EXPECT_NO_THROW(publisher.publish({"policy", 1, 2}));
}

TEST(JobProgress, AJobsChildPublishesToTheFileTheParentReads) {
  const fs::path dir = scratch("child");
  Job job{"child", {"/bin/sh", "-c",
                    "printf '{\"label\":\"policy\",\"done\":7,\"total\":9,\"eta_seconds\":4}' > \"$" +
                        std::string(kProgressFileVariable) + "\""},
          dir / "child.log"};
  std::ofstream(progress_file_of(job)) << R"({"label":"stale","done":1,"total":2})";
  const auto results = run_jobs({job}, 1, {});
  ASSERT_EQ(results.size(), 1u);
  EXPECT_TRUE(results[0].ok()) << tail_of(job.log, 10);
  EXPECT_EQ(progress_of(job), "policy 7/9, eta 4 s");
}

TEST(JobProgress, NoReportYetShowsNothing) {
  const Job job{"quiet", {"/bin/true"}, scratch("quiet") / "quiet.log"};
  EXPECT_EQ(progress_of(job), "");
  std::ofstream(progress_file_of(job)) << "not json";
  EXPECT_EQ(progress_of(job), "");
}

}  // namespace
}  // namespace gambench::host
