// The --trace writer: one JSON line per action, under FILE.partial until finish().
#include "evaluation/action_trace.hpp"

#include <fstream>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/config_loader.hpp"
#include "evaluation/episode_journal.hpp"

namespace gambench::host {
namespace {

using ::testing::HasSubstr;

std::filesystem::path fresh_folder(const std::string& name) {
  const auto folder = std::filesystem::temp_directory_path() / ("gambench_action_trace_" + name);
  std::filesystem::remove_all(folder);
  return folder;
}

std::vector<nlohmann::json> read_lines(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<nlohmann::json> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

struct TraceStep {
  Observation observation;
  Action action;
  EpisodeSpec spec;
  PolicyStep step;

  TraceStep() {
    observation.proprio.end_effector.position = {0.3, 0.0, 0.2};
    observation.proprio.gripper = 0.5;
    ObjectState spoon;
    spoon.name = "spoon";
    spoon.pose.position = {0.35, 0.05, 0.01};
    observation.objects.push_back(spoon);
    action.position = {0.31, 0.01, 0.19};
    action.gripper = -1.0;
    spec.task = "put_spoon";
    spec.index = 7;
    spec.seed = 3;
    step.step = 4;
    step.replan = 1;
    step.chunk_index = 2;
    step.observation = &observation;
    step.action = &action;
  }
};

TEST(ActionTraceWriter, StreamsToThePartialFileAndRenamesOnFinish) {
  const auto folder = fresh_folder("finish");
  const auto path = folder / "sub" / "trace.jsonl";
  ActionTraceWriter trace(path, "--trace");
  const TraceStep s;
  trace.write(0, s.spec, s.step);
  // Flushed per line: readable before finish(), and only under the partial name.
  EXPECT_FALSE(std::filesystem::exists(path));
  ASSERT_EQ(read_lines(journal_path_for(path)).size(), 1u);
  trace.write(1, s.spec, s.step, &s.action);
  trace.finish();
  EXPECT_FALSE(std::filesystem::exists(journal_path_for(path)));
  const auto lines = read_lines(path);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].at("task"), "put_spoon");
  EXPECT_EQ(lines[0].at("grid_index"), 7);
  EXPECT_EQ(lines[0].at("seed"), 3);
  EXPECT_EQ(lines[0].at("step"), 4);
  EXPECT_EQ(lines[0].at("replan"), 1);
  EXPECT_EQ(lines[0].at("chunk_index"), 2);
  EXPECT_DOUBLE_EQ(lines[0].at("gripper").get<double>(), 0.5);
  EXPECT_EQ(lines[0].at("objects").at(0).at("name"), "spoon");
  EXPECT_DOUBLE_EQ(lines[0].at("action").at("gripper").get<double>(), -1.0);
  EXPECT_FALSE(lines[0].contains("demonstrated"));
  EXPECT_EQ(lines[1].at("episode"), 1);
  EXPECT_EQ(lines[1].at("demonstrated"), lines[1].at("action"));
  std::filesystem::remove_all(folder);
}

TEST(ActionTraceWriter, AStepWithTheTasksEvaluationCarriesItAsState) {
  const auto folder = fresh_folder("state");
  const auto path = folder / "trace.jsonl";
  ActionTraceWriter trace(path, "--trace");
  TraceStep s;
  trace.write(0, s.spec, s.step);  // an episode's first action: nothing evaluated yet
  StepResult evaluated;
  evaluated.grasped = true;
  evaluated.stages_completed = 1;
  evaluated.failure_reason = "not above target";
  evaluated.diagnostics = {{"phase_reached", 2.0}, {"gap", 0.04}};
  s.step.state = &evaluated;
  trace.write(0, s.spec, s.step);
  trace.finish();
  const auto lines = read_lines(path);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_FALSE(lines[0].contains("state"));
  const auto& state = lines[1].at("state");
  EXPECT_EQ(state.at("grasped"), true);
  EXPECT_EQ(state.at("success"), false);
  EXPECT_EQ(state.at("stages_completed"), 1);
  EXPECT_EQ(state.at("failure_reason"), "not above target");
  EXPECT_DOUBLE_EQ(state.at("diagnostics").at("phase_reached").get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(state.at("diagnostics").at("gap").get<double>(), 0.04);
  std::filesystem::remove_all(folder);
}

TEST(ActionTraceWriter, AnUnfinishedTraceLeavesNoFileUnderItsFinalName) {
  const auto folder = fresh_folder("unfinished");
  const auto path = folder / "trace.jsonl";
  {
    ActionTraceWriter trace(path, "--trace");
    const TraceStep s;
    trace.write(0, s.spec, s.step);
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_EQ(read_lines(journal_path_for(path)).size(), 1u);
  std::filesystem::remove_all(folder);
}

TEST(ActionTraceWriter, AnUnwritablePathIsAnErrorNamingTheOption) {
  const auto folder = fresh_folder("unwritable");
  std::filesystem::create_directories(journal_path_for(folder / "trace.jsonl"));  // a folder where the file goes
  try {
    ActionTraceWriter trace(folder / "trace.jsonl", "--trace");
    FAIL() << "expected ConfigErrors";
  } catch (const ConfigErrors& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u);
    EXPECT_EQ(e.diagnostics()[0].location, "--trace");
    EXPECT_THAT(e.diagnostics()[0].message, HasSubstr("cannot write"));
  }
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace gambench::host
