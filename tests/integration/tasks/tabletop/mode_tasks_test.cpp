// The tasks where averaging two valid behaviours fails (plugins/tasks/modes): the
// expert's mode, read from what the arm did, is the one its strategy meant; the mean of
// the strategies' paths fails each task; touching the post fails an episode for good.
#include <gtest/gtest.h>

#include <filesystem>

#include "state_config.hpp"
#include "tabletop/tabletop_task.hpp"
#include "tabletop/task_file.hpp"

namespace gambench::tabletop {
namespace {

std::filesystem::path mode_task_file(const std::string& name) {
  return std::filesystem::path(GAMBENCH_SOURCE_TASK_DIR) / "modes" / (name + ".toml");
}

double diagnostic(const StepResult& step, const std::string& name) {
  for (const auto& d : step.diagnostics) {
    if (d.name == name) return d.value;
  }
  ADD_FAILURE() << "no diagnostic '" << name << "'";
  return 0;
}

struct Episode {
  StepResult last;
  std::string strategy;
};

Episode run_expert(TabletopTask& task, std::size_t index, std::uint64_t expert_seed) {
  const EpisodeSpec spec = task.episodes()[index];
  Observation observation = task.reset(spec);
  auto expert = task.expert();
  expert->reset(spec, expert_seed);
  Episode episode{{}, expert->strategy()};
  while (!episode.last.done) {
    episode.last = task.step(expert->act(observation));
    observation = episode.last.observation;
  }
  return episode;
}

class ModeTask : public ::testing::TestWithParam<std::string> {};

TEST_P(ModeTask, TheModeReadFromTheEpisodeIsTheOneItsStrategyMeant) {
  TabletopTask task(read_task_file(mode_task_file(GetParam())));
  const TaskDefinition& d = task.definition();
  task.configure(test::state_config(d.control_hz, d.max_steps));
  for (std::uint64_t seed : {1000u, 1001u, 1002u, 1003u}) {
    const Episode episode = run_expert(task, 0, seed);
    ASSERT_TRUE(episode.last.success_strict) << episode.strategy << ": " << episode.last.failure_reason;
    const int mode = static_cast<int>(diagnostic(episode.last, "mode"));
    ASSERT_GE(mode, 0) << episode.strategy;
    EXPECT_EQ(episode.strategy.rfind(d.modes.names[static_cast<std::size_t>(mode)], 0), 0u)
        << episode.strategy << " labelled " << d.modes.names[static_cast<std::size_t>(mode)];
    EXPECT_EQ(diagnostic(episode.last, "mode_switches"), 0.0) << episode.strategy;
    EXPECT_EQ(diagnostic(episode.last, "modes"), static_cast<double>(d.modes.names.size()));
  }
}

TEST_P(ModeTask, TheMeanOfTheStrategiesPathsFails) {
  TabletopTask task(read_task_file(mode_task_file(GetParam())));
  const TaskDefinition& d = task.definition();
  task.configure(test::state_config(d.control_hz, d.max_steps, "mean_of_strategies"));
  for (std::size_t index : {std::size_t{0}, std::size_t{13}}) {
    const Episode episode = run_expert(task, index, 1000 + index);
    EXPECT_EQ(episode.strategy, "mean_of_strategies");
    EXPECT_FALSE(episode.last.success) << d.name << " configuration " << index;
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, ModeTask, ::testing::Values("avoid", "either_grasp", "either_order"));

TEST(AvoidTask, TouchingThePostFailsTheEpisodeEvenOnceTheBlockIsOnTheTray) {
  TabletopTask task(read_task_file(mode_task_file("avoid")));
  task.configure(test::state_config(5.0, 80));
  Observation observation = task.reset(task.episodes()[0]);
  Action hold;
  hold.position = observation.proprio.end_effector.position;
  hold.rotation = observation.proprio.end_effector.rotation;
  const sim::Transform post = task.world().object("post").pose();
  // Pressed 5 mm into the post, for one physics step.
  task.world().object("block").set_pose(
      sim::make_transform(post.translation() + Vec3d(-0.030, 0, 0.015 - post.translation().z()), sim::Mat3d::Identity()));
  task.world().step();
  EXPECT_EQ(task.evaluate().failure_reason, "hit_obstacle");
  const sim::Transform tray = task.world().object("tray").pose();
  task.world().object("block").set_pose(sim::make_transform(tray.translation() + Vec3d(0, 0, 0.02), sim::Mat3d::Identity()));
  StepResult later;
  for (int i = 0; i < 5; ++i) later = task.step(hold);
  EXPECT_FALSE(later.success);
  EXPECT_EQ(later.failure_reason, "hit_obstacle");
}

}  // namespace
}  // namespace gambench::tabletop
