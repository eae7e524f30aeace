#include "tabletop/tabletop_task.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "expert.hpp"
#include "readers.hpp"
#include "sim/widowx.hpp"
#include "sim/wrist_camera.hpp"

namespace gambench::tabletop {
namespace {

Pose to_pose(const sim::Transform& t) {
  Pose pose;
  for (int i = 0; i < 3; ++i) pose.position[static_cast<std::size_t>(i)] = t.translation()[i];
  const Vec3d r = sim::rotation_vector(t.linear());
  for (int i = 0; i < 3; ++i) pose.rotation[static_cast<std::size_t>(i)] = r[i];
  return pose;
}

// Deterministic noise of an episode from its seed and index, never from global state.
std::mt19937_64 episode_rng(const EpisodeSpec& spec, std::uint64_t stream) {
  std::seed_seq seq{static_cast<std::uint32_t>(spec.seed), static_cast<std::uint32_t>(spec.seed >> 32),
                    static_cast<std::uint32_t>(spec.index), static_cast<std::uint32_t>(stream)};
  return std::mt19937_64(seq);
}

// What the expert grasps: picked objects and pulled handles.
std::vector<std::string> picked_objects(const TaskDefinition& d) {
  std::vector<std::string> picked;
  for (const auto& p : d.expert.primitives) {
    const bool grasps = p.kind == PrimitiveKind::pick || p.kind == PrimitiveKind::pull;
    if (grasps && std::find(picked.begin(), picked.end(), p.object) == picked.end()) {
      picked.push_back(p.object);
    }
  }
  return picked;
}

}  // namespace

double wrap_angle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

double nearest_equivalent_yaw(double yaw, double period, double reference) {
  if (!(period > 0)) throw std::invalid_argument("nearest_equivalent_yaw: the period must be positive");
  const double turns = std::round(wrap_angle(reference - yaw) / period);
  return wrap_angle(yaw + turns * period);
}

double yaw_of(const sim::Mat3d& r) { return std::atan2(r(1, 0), r(0, 0)); }

double gripper_yaw(const sim::Mat3d& r) { return std::atan2(-r(0, 1), r(1, 1)); }

double parameter(const EpisodeSpec& spec, const std::string& name) {
  for (const auto& p : spec.parameters) {
    if (p.name == name) return p.value;
  }
  throw std::invalid_argument("episode of task '" + spec.task + "' has no parameter '" + name + "'");
}

TabletopTask::TabletopTask(TaskDefinition definition)
    : definition_(std::move(definition)), picked_(picked_objects(definition_)), goal_(definition_.goal),
      modes_(definition_) {
  for (const auto& o : definition_.objects) heights_.push_back(start_height(definition_, o));
  max_steps_ = definition_.max_steps;
  control_hz_ = definition_.control_hz;
}

TabletopTask::~TabletopTask() = default;

ConfigSchema TabletopTask::config_schema() const {
  ConfigSchema schema;
  schema.real("control_hz", definition_.control_hz, 0.5, 100.0, "policy actions per second");
  schema.real("physics_hz", 500.0, 50.0, 5000.0, "physics steps per second (a multiple of control_hz)");
  schema.integer("max_steps", definition_.max_steps, 1.0, 10000.0, "control steps per episode");
  schema.integer("image_size", 0, 0.0, 1024.0, "square RGB observation size in pixels (0: state only)");
  schema.boolean("wrist_camera", false,
                 "also render the camera on the gripper (eye_in_hand_rgb) at image_size; needs image_size > 0");
  schema.choice("expert", "demonstrator", {"demonstrator", "mean_of_strategies"},
                "the scripted expert: one strategy drawn per episode, or the mean of every strategy's path");
  return schema;
}

void TabletopTask::configure(const Config& config) {
  control_hz_ = config.real("control_hz");
  physics_hz_ = config.real("physics_hz");
  const double ratio = physics_hz_ / control_hz_;
  if (std::abs(ratio - std::round(ratio)) > 1e-9) {
    throw ConfigError("physics_hz", "physics_hz (" + std::to_string(physics_hz_) + ") must be a multiple of control_hz (" +
                                        std::to_string(control_hz_) + ")");
  }
  max_steps_ = static_cast<int>(config.integer("max_steps"));
  image_size_ = static_cast<int>(config.integer("image_size"));
  wrist_camera_ = config.boolean("wrist_camera");
  expert_kind_ = config.string("expert");
  if (wrist_camera_ && image_size_ == 0) {
    throw ConfigError("wrist_camera", "wrist_camera=true renders at image_size, which is 0 (state only); set image_size "
                                      "> 0 or wrist_camera=false");
  }
}

TaskInfo TabletopTask::info() const {
  TaskInfo info;
  info.name = definition_.name;
  info.instruction = definition_.instruction;
  info.control_hz = control_hz_;
  info.physics_hz = physics_hz_;
  info.max_steps = max_steps_;
  std::vector<std::string> objects;
  for (const auto& o : definition_.objects) objects.push_back(o.name);
  info.observation = {image_size_ > 0, image_size_, image_size_, objects, wrist_camera_};
  return info;
}

std::vector<EpisodeSpec> TabletopTask::episodes() const { return definition_.layout.grid; }

EpisodeSpec TabletopTask::random_episode(std::uint64_t seed) const {
  std::mt19937_64 rng(seed * 0x2545F4914F6CDD1DULL + 17);
  auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  const auto& random = definition_.layout.random;
  std::vector<Vec3d> drawn(random.size(), Vec3d::Zero());
  auto too_close = [&] {
    for (std::size_t i = 0; i < drawn.size(); ++i) {
      for (std::size_t j = i + 1; j < drawn.size(); ++j) {
        if (std::hypot(drawn[i].x() - drawn[j].x(), drawn[i].y() - drawn[j].y()) < definition_.layout.min_separation) {
          return true;
        }
      }
    }
    return false;
  };
  do {
    for (std::size_t i = 0; i < random.size(); ++i) {
      drawn[i].x() = uniform(random[i].region[0], random[i].region[2]);
      drawn[i].y() = uniform(random[i].region[1], random[i].region[3]);
    }
  } while (too_close());
  for (std::size_t i = 0; i < random.size(); ++i) {
    const auto& yaws = random[i].yaws;
    if (yaws.empty()) continue;
    drawn[i].z() = yaws.at(std::uniform_int_distribution<std::size_t>(0, yaws.size() - 1)(rng)) +
                   uniform(-random[i].yaw_jitter, random[i].yaw_jitter);
  }
  std::map<std::string, Vec3d> placed;
  for (std::size_t i = 0; i < random.size(); ++i) placed[random[i].object] = drawn[i];
  EpisodeSpec spec = placement_episode(definition_, 1000000, placed);  // index: not a grid episode
  spec.seed = seed;
  return spec;
}

// Evaluation shifts, drawn from the episode seed: the scene's look, the camera, or the
// friction and mass of the objects the expert picks.
void TabletopTask::apply_shift(const EpisodeSpec& episode, std::vector<sim::SurfaceMaterial>& materials,
                               std::vector<double>& mass_scales) {
  std::mt19937_64 shift_rng = episode_rng(episode, 2);
  auto draw = [&](double amplitude) { return std::uniform_real_distribution<double>(-amplitude, amplitude)(shift_rng); };
  const double m = std::clamp(episode.shift.magnitude, 0.0, 1.0);
  lighting_ = sim::Lighting{};
  table_colour_ = Vec4d(0.62, 0.48, 0.33, 1);
  table_checker_size_ = 0.0;
  camera_ = sim::Camera{};
  Vec3d eye(0.75, -0.45, 0.55), look(0.3, 0.0, 0.02);
  switch (episode.shift.kind) {
    case ShiftKind::visual:
      table_colour_.head<3>() =
          (table_colour_.head<3>() + m * Vec3d(draw(0.4), draw(0.4), draw(0.4))).cwiseMax(0.05).cwiseMin(0.95);
      lighting_.background = (lighting_.background + m * Vec3d(draw(0.4), draw(0.4), draw(0.4))).cwiseMax(0.0).cwiseMin(1.0);
      lighting_.direction = Vec3d(draw(1.0), draw(1.0), 1.0);
      // A checkered table cloth of random cell size and second colour.
      table_checker_size_ = m > 0 ? 0.03 + 0.05 * (0.5 + 0.5 * draw(1.0)) : 0.0;
      table_checker_.head<3>() =
          (table_colour_.head<3>() + Vec3d(draw(0.5), draw(0.5), draw(0.5))).cwiseMax(0.0).cwiseMin(1.0);
      lighting_.intensity *= 1.0 + m * draw(0.5);
      break;
    case ShiftKind::camera:
      eye += m * Vec3d(draw(0.08), draw(0.08), draw(0.05));
      look += m * Vec3d(draw(0.03), draw(0.03), 0.0);
      break;
    case ShiftKind::dynamics:
      for (const auto& name : picked_) {
        materials[static_cast<std::size_t>(definition_.object_index(name))].friction *= 1.0 + m * draw(0.5);
      }
      for (const auto& name : picked_) mass_scales[static_cast<std::size_t>(definition_.object_index(name))] = 1.0 + m * draw(0.5);
      break;
    case ShiftKind::none:
      break;
  }
  camera_.pose = sim::Camera::look_at(eye, look);
}

Observation TabletopTask::reset(const EpisodeSpec& episode) {
  if (robot_.links.empty()) {
    robot_ = sim::load_urdf(sim::asset_path("robots/widowx250/widowx250.urdf"));
    table_ = sim::load_urdf(sim::asset_path("scene/table.urdf"));
    for (const sim::UrdfModel* model : {&robot_, &table_}) {
      if (!model->warnings.empty()) throw sim::UrdfError(model->warnings.front());
    }
  }
  if (episode.task != definition_.name) {
    throw std::invalid_argument("episode is for task '" + episode.task + "', not '" + definition_.name + "'");
  }
  std::mt19937_64 noise = episode_rng(episode, 1);
  auto jitter = [&](double amplitude) { return std::uniform_real_distribution<double>(-amplitude, amplitude)(noise); };
  std::vector<Vec3d> places;
  for (const auto& o : definition_.objects) {
    const double noise_xy = definition_.layout.position_noise;
    const double x = parameter(episode, o.name + "_x") + jitter(noise_xy);
    const double y = parameter(episode, o.name + "_y") + jitter(noise_xy);
    const double yaw = parameter(episode, o.name + "_yaw") + (o.yaw_noise > 0 ? jitter(o.yaw_noise) : 0.0);
    places.emplace_back(x, y, yaw);
  }

  sim::WorldOptions options;
  options.physics_hz = physics_hz_;
  world_ = std::make_unique<sim::World>(options);
  world_->add_object("table", table_, sim::Transform::Identity(), {}, true);
  auto& arm = world_->add_articulated("robot", robot_, sim::Transform::Identity(), true);
  controller_ = std::make_unique<sim::ArmController>(*world_, arm, sim::widowx_arm_spec());
  controller_->reset(sim::widowx_home_pose(), 1.0);
  std::vector<sim::SurfaceMaterial> materials;
  for (const auto& o : definition_.objects) materials.push_back(o.material);
  std::vector<double> mass_scales(definition_.objects.size(), 0.0);  // 0: not shifted
  apply_shift(episode, materials, mass_scales);
  for (std::size_t i = 0; i < definition_.objects.size(); ++i) {
    const auto& o = definition_.objects[i];
    const sim::Transform pose = sim::make_transform(
        Vec3d(places[i].x(), places[i].y(), heights_[i]), Eigen::AngleAxisd(places[i].z(), Vec3d::UnitZ()).toRotationMatrix());
    if (o.articulated()) {
      world_->add_articulated(o.name, o.model, pose, true, materials[i]).set_joint_positions({{o.joint, o.joint_start}});
      continue;
    }
    auto& object = world_->add_object(o.name, o.model, pose, materials[i], !o.movable);
    if (mass_scales[i] > 0) object.set_mass(object.mass() * mass_scales[i]);
  }
  for (int i = 0; i < 10; ++i) world_->step();  // let contacts settle
  steps_ = 0;
  grasped_ = false;
  phase_reached_ = 0;
  goal_.reset();
  modes_.reset(*world_);
  return observe();
}

Observation TabletopTask::observe() {
  Observation observation;
  observation.instruction = definition_.instruction;
  const sim::Transform tool = controller_->tool_pose();
  observation.proprio.end_effector = to_pose(tool);
  observation.proprio.gripper = controller_->gripper_state();
  observation.proprio.joint_positions = controller_->all_joint_positions();
  // An articulated fixture is observed by its moving link, whose pose shows the joint.
  for (const auto& o : definition_.objects) {
    const sim::Transform pose =
        o.articulated() ? world_->articulated(o.name).link_pose(o.moving_link) : world_->object(o.name).pose();
    observation.objects.push_back({o.name, to_pose(pose)});
  }
  if (image_size_ > 0) observation.rgb = render(image_size_, image_size_);
  // The robot stands at the world origin, so its base frame is the world's.
  if (wrist_camera_) observation.wrist_rgb = render_from(sim::wrist_camera(tool, image_size_, image_size_));
  return observation;
}

Image TabletopTask::render(int width, int height) { return render_from(camera_.resized(width, height)); }

Image TabletopTask::render_from(const sim::Camera& camera) {
  if (!world_) throw std::logic_error("render() before reset()");
  if (!renderer_) {
    if (!renderer_error_.empty()) throw std::runtime_error(renderer_error_);
    renderer_ = sim::Renderer::create(renderer_error_);
    if (!renderer_) throw std::runtime_error(renderer_error_);
  }
  auto items = sim::draw_items(*world_);
  const auto& table_link = world_->object("table").model().links[0];
  const sim::Geometry* table_top = table_link.visuals.empty() ? nullptr : &table_link.visuals[0].geometry;
  for (auto& item : items) {
    if (item.geometry == table_top) {
      item.rgba = table_colour_;
      item.checker_size = table_checker_size_;
      item.checker_rgba = table_checker_;
    }
  }
  const sim::RgbImage frame = renderer_->render(items, camera, lighting_);
  return Image{frame.width, frame.height, frame.rgb};
}

StepResult TabletopTask::evaluate() {
  const GoalState goal = goal_.update(*world_, *controller_);
  update_phase(goal);
  StepResult result;
  result.success = goal.success;
  result.success_strict = goal.success_strict;
  result.failure_reason = goal.failure_reason;
  result.stages_completed = goal.stages_completed;
  result.stages = static_cast<int>(definition_.goal.stages.size());
  result.diagnostics = goal.diagnostics;
  result.diagnostics.push_back({"phase_reached", static_cast<double>(phase_reached_)});
  return result;
}

void TabletopTask::update_phase(const GoalState& goal) {
  constexpr double kLifted = 0.03;  // metres above its start, held
  int phase = grasped_ ? 1 : 0;
  for (const auto& name : picked_) {
    const int i = definition_.object_index(name);
    if (definition_.objects[static_cast<std::size_t>(i)].articulated() || !controller_->grasp(name).grasped) continue;
    if (world_->object(name).pose().translation().z() - heights_[static_cast<std::size_t>(i)] >= kLifted) phase = 2;
  }
  if (goal.over_target) phase = std::max(phase, 3);
  if (goal.success) phase = 4;
  phase_reached_ = std::max(phase_reached_, phase);
}

StepResult TabletopTask::step(const Action& action) {
  if (!world_) throw std::logic_error("step() before reset()");
  const int physics_steps = static_cast<int>(std::lround(physics_hz_ / control_hz_));
  const sim::ControlReport report =
      controller_->apply(Vec3d(action.position[0], action.position[1], action.position[2]),
                         Vec3d(action.rotation[0], action.rotation[1], action.rotation[2]), action.gripper, physics_steps);
  ++steps_;
  bool left = false, right = false;
  for (const auto& name : picked_) {
    const sim::GraspState grasp = controller_->grasp(name);
    grasped_ = grasped_ || grasp.grasped;
    left = left || grasp.left_touching;
    right = right || grasp.right_touching;
  }
  StepResult result = evaluate();
  if (definition_.modes.defined()) {
    modes_.update(*world_, *controller_);
    for (const auto& d : modes_.diagnostics()) result.diagnostics.push_back(d);
  }
  result.grasped = grasped_;
  result.done = steps_ >= max_steps_;
  result.diagnostics.push_back({"ik_position_error", report.position_error});
  result.diagnostics.push_back({"ik_rotation_error", report.rotation_error});
  result.diagnostics.push_back({"left_finger_touching", left ? 1.0 : 0.0});
  result.diagnostics.push_back({"right_finger_touching", right ? 1.0 : 0.0});
  result.observation = observe();
  return result;
}

std::unique_ptr<Expert> TabletopTask::expert() { return std::make_unique<TabletopExpert>(*this); }

}  // namespace gambench::tabletop
