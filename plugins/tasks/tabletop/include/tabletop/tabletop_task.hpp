// A task file's scene on the WidowX: the objects placed by the grid or a random draw
// (with reset noise), the goal judged after every control step, observations (object
// poses, proprioception, optional frames), evaluation shifts and the scripted expert.
#pragma once

#include <gambench/task.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/arm_controller.hpp"
#include "sim/renderer.hpp"
#include "tabletop/goal.hpp"
#include "tabletop/modes.hpp"
#include "tabletop/task_definition.hpp"

namespace gambench::tabletop {

class TabletopTask final : public Task {
 public:
  explicit TabletopTask(TaskDefinition definition);
  ~TabletopTask() override;

  ConfigSchema config_schema() const override;
  void configure(const Config& config) override;
  TaskInfo info() const override;
  std::vector<EpisodeSpec> episodes() const override;
  EpisodeSpec random_episode(std::uint64_t seed) const override;
  Observation reset(const EpisodeSpec& episode) override;
  StepResult step(const Action& action) override;
  std::unique_ptr<Expert> expert() override;
  Image render(int width, int height) override;

  const TaskDefinition& definition() const { return definition_; }
  sim::World& world() { return *world_; }
  sim::ArmController& controller() { return *controller_; }
  // The goal judged on the simulator state now (advances the strict-success count).
  StepResult evaluate();
  // The expert that `expert()` gives: "demonstrator" draws one strategy per episode,
  // "mean_of_strategies" follows the mean of every strategy's path (the average a
  // regression of the demos would learn), to show that averaging fails a task.
  const std::string& expert_kind() const { return expert_kind_; }

 private:
  Observation observe();
  void update_phase(const GoalState& goal);
  Image render_from(const sim::Camera& camera);
  void apply_shift(const EpisodeSpec& episode, std::vector<sim::SurfaceMaterial>& materials,
                   std::vector<double>& mass_scales);

  TaskDefinition definition_;
  std::vector<std::string> picked_;  // objects the expert picks: grasps count for these
  std::vector<double> heights_;      // each object's frame height at reset
  double control_hz_ = 5, physics_hz_ = 500;
  int max_steps_ = 60;
  int image_size_ = 0;
  bool wrist_camera_ = false;
  sim::UrdfModel robot_, table_;
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<sim::ArmController> controller_;
  std::unique_ptr<sim::Renderer> renderer_;
  std::string renderer_error_;
  GoalTracker goal_;
  ModeTracker modes_;
  std::string expert_kind_ = "demonstrator";
  sim::Camera camera_;
  sim::Lighting lighting_;
  Vec4d table_colour_{0.62, 0.48, 0.33, 1};
  double table_checker_size_ = 0.0;  // the visual shift's table texture
  Vec4d table_checker_{0, 0, 0, 1};
  int steps_ = 0;
  bool grasped_ = false;
  // How far the episode got: 0 approach, 1 grasped, 2 lifted, 3 over the target, 4 the
  // goal held at some step (where a failed episode was lost).
  int phase_reached_ = 0;
};

// An angle in (-pi, pi].
double wrap_angle(double a);

// Of the yaws `yaw + k * period`, the one nearest `reference`, in (-pi, pi]. A
// parallel-jaw gripper grasps the same way turned by pi, a cube also turned by pi/2.
double nearest_equivalent_yaw(double yaw, double period, double reference);

// The yaw of an object's x axis, and of a top-down gripper (from its y axis, the fingers'
// closing direction, which stays horizontal when the tool's x axis points down).
double yaw_of(const sim::Mat3d& rotation);
double gripper_yaw(const sim::Mat3d& rotation);

// A named parameter of an episode; throws naming the task if it is absent.
double parameter(const EpisodeSpec& spec, const std::string& name);

}  // namespace gambench::tabletop
