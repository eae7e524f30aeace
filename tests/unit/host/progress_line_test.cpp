// The one progress format: its text, in place on a terminal, throttled in a log.
#include "process/progress_line.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sstream>

namespace gambench::host {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

TEST(ProgressLine, FormatGivesCountsRateAndEta) {
  EXPECT_EQ(format_progress("evaluate", 48, 384, "episodes", "3 successes", 32.0),
            "evaluate 48/384 episodes, 3 successes | 1.50 episodes/s, eta 224 s");
  EXPECT_EQ(format_progress("collect put_spoon", 0, 50, "demos", "", 5.0), "collect put_spoon 0/50 demos | 0.00 demos/s, eta ?");
  EXPECT_EQ(format_progress("expert stack_block", 96, 96, "episodes", "", 8.0),
            "expert stack_block 96/96 episodes | 12 episodes/s, eta 0 s");
}

TEST(ProgressLine, TheEtaCountsOnlyTheItemsTimedSinceTheFirstReport) {
  // A stage first reported at step 25, 10 s later at step 125: 100 steps per 10 s, 875 to go.
  EXPECT_DOUBLE_EQ(progress_rate(125, 1000, 10.0, 25).eta_seconds, 87.5);
  EXPECT_DOUBLE_EQ(progress_rate(125, 1000, 10.0, 25).per_second, 10.0);
  EXPECT_DOUBLE_EQ(progress_rate(1000, 1000, 10.0, 25).eta_seconds, 0.0);
  EXPECT_EQ(format_progress("policy", 125, 1000, "steps", "", 10.0, 25), "policy 125/1000 steps | 10 steps/s, eta 88 s");
}

TEST(ProgressLine, NoEstimateBeforeAnythingIsTimed) {
  // At a stage's first report nothing has been timed: an estimate of 0 s would be a lie.
  EXPECT_LT(progress_rate(25, 10000, 0.0, 25).eta_seconds, 0.0);
  EXPECT_LT(progress_rate(0, 10000, 3.0).eta_seconds, 0.0);
  EXPECT_LT(progress_rate(30, 10000, 0.0, 25).eta_seconds, 0.0);
}

TEST(ProgressLine, ARestartedStageTimesItsRateFromItsFirstReport) {
  std::ostringstream out;
  double now = 0;
  {
    ProgressLine line(out, /*terminal=*/false, 10.0, [&] { return now; });
    now = 100;  // a first stage took 100 s
    line.restart(50);
    line.update("policy", 50, 1050, "steps");
    now = 110;
    line.update("policy", 150, 1050, "steps");
  }
  EXPECT_THAT(out.str(), HasSubstr("policy 50/1050 steps | 0.00 steps/s, eta ?\n"));
  EXPECT_THAT(out.str(), HasSubstr("policy 150/1050 steps | 10 steps/s, eta 90 s\n"));
}

TEST(ProgressLine, ALogGetsALineEveryIntervalAndTheLast) {
  std::ostringstream out;
  double now = 100;
  {
    ProgressLine line(out, /*terminal=*/false, 10.0, [&] { return now; });
    for (int done = 0; done <= 25; ++done, now += 1) line.update("evaluate", done, 25, "episodes");
  }
  std::vector<std::string> lines;
  std::istringstream in(out.str());
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 4u) << out.str();  // at 0, 10 and 20 s, and the last item
  EXPECT_EQ(lines[0].rfind("evaluate 0/25 episodes", 0), 0u);
  EXPECT_EQ(lines[1].rfind("evaluate 10/25 episodes", 0), 0u);
  EXPECT_EQ(lines[3].rfind("evaluate 25/25 episodes", 0), 0u);
  EXPECT_THAT(out.str(), Not(HasSubstr("\r")));
}

TEST(ProgressLine, ATerminalLineIsRewrittenInPlaceAndNotesDoNotRunIntoIt) {
  std::ostringstream out;
  double now = 0;
  {
    ProgressLine line(out, /*terminal=*/true, 10.0, [&] { return now; });
    line.update("collect t", 1, 2, "demos");
    now = 1;
    line.note("episode 3 failed");
    line.update("collect t", 2, 2, "demos");
  }
  EXPECT_EQ(out.str(),
            "\rcollect t 1/2 demos | 0.00 demos/s, eta ?\033[K\r\033[Kepisode 3 failed\n"
            "\rcollect t 2/2 demos | 2.00 demos/s, eta 0 s\033[K\n");
}

}  // namespace
}  // namespace gambench::host
