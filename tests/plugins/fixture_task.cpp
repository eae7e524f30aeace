// A working task for the host's tests: a point end effector moves at most 5 cm per
// step towards the commanded position; success when it is within 1 cm of the goal.
#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <gambench/plugin.hpp>

namespace {

class FixtureTask;

class FixtureExpert final : public gambench::Expert {
 public:
  explicit FixtureExpert(const FixtureTask& task) : task_(task) {}
  void reset(const gambench::EpisodeSpec&, std::uint64_t seed) override { scale_ = 1.0 + 0.1 * (seed % 3); }
  gambench::Action act(const gambench::Observation& observation) override;
  std::string strategy() const override { return "straight"; }
  double speed_scale() const override { return scale_; }
  bool finished() const override { return false; }

 private:
  const FixtureTask& task_;
  double scale_ = 1.0;
};

class FixtureTask final : public gambench::Task {
 public:
  gambench::ConfigSchema config_schema() const override {
    gambench::ConfigSchema schema;
    schema.integer("max_steps", 20, 1.0, 1000.0, "steps per episode");
    return schema;
  }
  void configure(const gambench::Config& config) override {
    max_steps_ = static_cast<int>(config.integer("max_steps"));
  }
  gambench::TaskInfo info() const override {
    return {"fixture_task", "move to the goal", 5.0, 5.0, max_steps_, {false, 0, 0, {"goal"}}};
  }
  std::vector<gambench::EpisodeSpec> episodes() const override {
    std::vector<gambench::EpisodeSpec> grid;
    for (std::uint32_t i = 0; i < 4; ++i) grid.push_back(episode(i, i, 0.1 * i));
    return grid;
  }
  gambench::EpisodeSpec random_episode(std::uint64_t seed) const override {
    return episode(0, seed, static_cast<double>(seed % 7) / 20.0);
  }
  gambench::Observation reset(const gambench::EpisodeSpec& spec) override {
    goal_ = {spec.parameters.at(0).value, 0.2, 0.1};
    position_ = {0.0, 0.0, 0.2};
    steps_ = 0;
    return observe();
  }
  gambench::StepResult step(const gambench::Action& action) override {
    gambench::Vec3 delta;
    double norm = 0;
    for (int i = 0; i < 3; ++i) delta[i] = action.position[i] - position_[i], norm += delta[i] * delta[i];
    norm = std::sqrt(norm);
    const double scale = norm > 0.05 ? 0.05 / norm : 1.0;
    for (int i = 0; i < 3; ++i) position_[i] += scale * delta[i];
    ++steps_;
    gambench::StepResult result;
    result.observation = observe();
    result.success = distance_to_goal() < 0.01;
    result.success_strict = result.success;
    result.done = steps_ >= max_steps_;
    if (!result.success) result.failure_reason = "not at goal";
    result.diagnostics = {{"distance", distance_to_goal()}};
    return result;
  }
  std::unique_ptr<gambench::Expert> expert() override { return std::make_unique<FixtureExpert>(*this); }
  gambench::Image render(int, int) override { throw std::runtime_error("fixture_task does not render"); }
  const gambench::Vec3& goal() const { return goal_; }

 private:
  static gambench::EpisodeSpec episode(std::uint32_t index, std::uint64_t seed, double goal_x) {
    gambench::EpisodeSpec spec;
    spec.task = "fixture_task";
    spec.index = index;
    spec.seed = seed;
    spec.parameters = {{"goal_x", goal_x}};
    return spec;
  }
  double distance_to_goal() const {
    double sum = 0;
    for (int i = 0; i < 3; ++i) sum += (goal_[i] - position_[i]) * (goal_[i] - position_[i]);
    return std::sqrt(sum);
  }
  gambench::Observation observe() const {
    gambench::Observation observation;
    observation.proprio.end_effector.position = position_;
    observation.objects = {{"goal", {goal_, {0, 0, 0}}}};
    observation.instruction = "move to the goal";
    return observation;
  }

  int max_steps_ = 20;
  int steps_ = 0;
  gambench::Vec3 goal_{0, 0, 0};
  gambench::Vec3 position_{0, 0, 0};
};

gambench::Action FixtureExpert::act(const gambench::Observation&) {
  gambench::Action action;
  action.position = task_.goal();
  return action;
}

}  // namespace

// Built twice: a second task (another name) gives experiments with suites two tasks.
#ifndef FIXTURE_TASK_NAME
#define FIXTURE_TASK_NAME "fixture_task"
#endif
GAMBENCH_REGISTER_TASK(FixtureTask, FIXTURE_TASK_NAME, "test fixture: a point moves to a goal")
