// Every task file the tabletop plugin ships (the WidowX tasks and the four LIBERO-like
// suites), cheaply: it loads with its 24-configuration grid, its expert solves two grid
// configurations strictly with every stage completed, and every goal predicate is false
// in the scene as it starts and true where the expert leaves it.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "state_config.hpp"
#include "tabletop/goal.hpp"
#include "tabletop/tabletop_task.hpp"
#include "tabletop/task_file.hpp"

namespace gambench::tabletop {
namespace {

std::vector<std::string> shipped_task_files() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(GAMBENCH_SOURCE_TASK_DIR)) {
    if (entry.is_regular_file() && entry.path().extension() == ".toml") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Each predicate's state, "stage k: text" for messages.
std::vector<std::pair<std::string, bool>> predicates(const TaskDefinition& d, sim::World& world) {
  std::vector<std::pair<std::string, bool>> out;
  for (std::size_t k = 0; k < d.goal.stages.size(); ++k) {
    for (const auto& p : d.goal.stages[k]) {
      out.emplace_back("stage " + std::to_string(k + 1) + ": " + p.text, evaluate_predicate(p, world).holds);
    }
  }
  return out;
}

class EveryTask : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryTask, LoadsAndItsExpertMakesEveryGoalTrueFromFalse) {
  TabletopTask task(read_task_file(GetParam()));
  const TaskDefinition& d = task.definition();
  task.configure(test::state_config(d.control_hz, d.max_steps));
  ASSERT_EQ(task.episodes().size(), 24u);
  for (std::size_t index : {std::size_t{0}, std::size_t{13}}) {
    const EpisodeSpec spec = task.episodes()[index];
    Observation observation = task.reset(spec);
    for (const auto& [text, holds] : predicates(d, task.world())) {
      EXPECT_FALSE(holds) << d.name << " configuration " << index << " at reset, " << text;
    }
    auto expert = task.expert();
    expert->reset(spec, 1000 + index);  // the expert seed `gambench expert` gives this configuration
    StepResult step;
    while (!step.done) {
      step = task.step(expert->act(observation));
      observation = step.observation;
    }
    EXPECT_TRUE(step.success_strict) << d.name << " configuration " << index << ": " << step.failure_reason;
    EXPECT_EQ(step.stages_completed, step.stages) << d.name << " configuration " << index;
    for (const auto& [text, holds] : predicates(d, task.world())) {
      EXPECT_TRUE(holds) << d.name << " configuration " << index << " at the end, " << text;
    }
  }
}

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
  return std::filesystem::path(info.param).stem().string();
}

INSTANTIATE_TEST_SUITE_P(Shipped, EveryTask, ::testing::ValuesIn(shipped_task_files()), test_name);

}  // namespace
}  // namespace gambench::tabletop
