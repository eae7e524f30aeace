// A tabletop pick-and-place task on the WidowX: a source object to put on (or in) a
// target, SimplerEnv's success rule plus a strict variant, observations, evaluation
// shifts and a scripted expert with random strategies and speed profiles. Each task
// plugin supplies only a PickPlaceDefinition.
#pragma once

#include <cmath>
#include <gambench/task.hpp>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "sim/arm_controller.hpp"
#include "sim/renderer.hpp"

namespace gambench::sim {

// What an operator would recognise as a different way of doing the task: the side the
// arm swings out to on its way to the grasp, and how high it carries the object. The
// wrist yaw is not a strategy: every strategy grasps at the same yaw, the one of the
// equivalent grasps nearest the gripper's heading (see nearest_equivalent_yaw).
struct ExpertStrategy {
  std::string name;
  int approach_side = 0;      // +1: via a point to the left of the straight approach, -1 right, 0 straight
  double lift_height = 0.08;  // metres above grasp and place heights while moving
};

// Of the yaws `yaw + k * period`, the one nearest `reference`, in (-pi, pi]. A
// parallel-jaw gripper grasps the same way turned by pi, a cube also turned by pi/2.
double nearest_equivalent_yaw(double yaw, double period, double reference);

struct PickPlaceDefinition {
  std::string name, instruction;
  int max_steps = 60;
  std::string source_asset, target_asset;  // paths under assets/
  bool target_static = true;
  SurfaceMaterial source_material, target_material;
  double source_rest_z = 0;  // height of the source frame when lying on the table
  double target_rest_z = 0;
  double gap_limit = 0.02;   // success: source bottom at most this far above the target's top
  bool below_rim_ok = false; // a basket: the source may rest below the target's top
  bool exclusive_contact = false;  // success also needs no contact but target and robot
  std::vector<EpisodeSpec> grid;   // 24 evaluation configurations
  // Random episodes (demonstrations): uniform in these boxes (xmin ymin xmax ymax), at
  // least min_separation apart. Unset, a box is the extent of the grid's positions grown
  // by 3 cm, so demonstrations surround every grid corner instead of ending at it.
  std::optional<Eigen::Vector4d> source_box, target_box;
  double min_separation = 0.12;
  std::vector<double> source_yaws;  // random episodes pick one, plus jitter
  std::vector<ExpertStrategy> strategies;
  // Gripper yaw at the grasp relative to the source's yaw, up to grasp_symmetry. The
  // fingers close along the tool's y axis, which at offset 0 is across the source's x
  // axis (its length).
  double grasp_yaw_offset = 0;
  double grasp_symmetry = M_PI;  // yaw turns after which the grasp is the same grasp
  double approach_offset = 0.06;  // metres from the straight approach to the via-point
  double grasp_height = 0.0;  // tool centre above the source frame at the grasp
  double grasp_along = 0.0;   // grasp point along the source's x axis
  double release_clearance = 0.012;  // source bottom above its support when released
  double speed_min = 0.85, speed_max = 1.3;
};

// 12 ordered (source, target) pairs of the corners of a square, times yaws (SimplerEnv).
std::vector<EpisodeSpec> corner_pair_grid(const std::string& task, const Vec3d& centre, double half_edge,
                                          const std::vector<double>& yaws, std::uint32_t first_index = 0);
double parameter(const EpisodeSpec& spec, const std::string& name);

class PickPlaceTask : public Task {
 public:
  explicit PickPlaceTask(PickPlaceDefinition definition);
  ~PickPlaceTask() override;

  ConfigSchema config_schema() const override;
  void configure(const Config& config) override;
  TaskInfo info() const override;
  std::vector<EpisodeSpec> episodes() const override;
  EpisodeSpec random_episode(std::uint64_t seed) const override;
  Observation reset(const EpisodeSpec& episode) override;
  StepResult step(const Action& action) override;
  std::unique_ptr<Expert> expert() override;
  Image render(int width, int height) override;

  const PickPlaceDefinition& definition() const { return definition_; }
  World& world() { return *world_; }
  ArmController& controller() { return *controller_; }
  // Success, strictness and the reason, from the simulator state now.
  StepResult evaluate();
  // Where a placed source rests: the target's top, or a basket's floor.
  double target_support_height() const;

 private:
  Observation observe();
  Image render_from(const Camera& camera);
  const Camera& camera() const { return camera_; }

  PickPlaceDefinition definition_;
  double control_hz_ = 5, physics_hz_ = 500;
  int max_steps_ = 60;
  int image_size_ = 0;
  bool wrist_camera_ = false;
  UrdfModel robot_, table_, source_, target_;
  std::unique_ptr<World> world_;
  std::unique_ptr<ArmController> controller_;
  std::unique_ptr<Renderer> renderer_;
  std::string renderer_error_;
  Camera camera_;
  Lighting lighting_;
  Vec4d table_colour_{0.62, 0.48, 0.33, 1};
  double table_checker_size_ = 0.0;  // the visual shift's table texture
  Vec4d table_checker_{0, 0, 0, 1};
  int steps_ = 0;
  bool grasped_ = false;
  int resting_steps_ = 0;
};

}  // namespace gambench::sim

// Registers a task plugin whose whole content is a PickPlaceDefinition returned by
// `definition` (a function in the plugin). Use after including <gambench/plugin.hpp>.
#define GAMBENCH_REGISTER_PICK_PLACE_TASK(Class, definition, plugin_name, plugin_description) \
  namespace {                                                                                \
  class Class final : public ::gambench::sim::PickPlaceTask {                                \
   public:                                                                                   \
    Class() : PickPlaceTask(definition()) {}                                                 \
  };                                                                                         \
  }                                                                                          \
  GAMBENCH_REGISTER_TASK(Class, plugin_name, plugin_description)
