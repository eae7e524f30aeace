#include "sim/pick_place_task.hpp"

#include <BulletCollision/CollisionShapes/btCollisionShape.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "sim/widowx.hpp"
#include "sim/wrist_camera.hpp"

namespace gambench::sim {
namespace {

Mat3d top_down(double yaw) {
  return Eigen::AngleAxisd(yaw, Vec3d::UnitZ()).toRotationMatrix() *
         Eigen::AngleAxisd(M_PI / 2, Vec3d::UnitY()).toRotationMatrix();
}

double wrap_angle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

Pose to_pose(const Transform& t) {
  Pose pose;
  for (int i = 0; i < 3; ++i) pose.position[static_cast<std::size_t>(i)] = t.translation()[i];
  const Vec3d r = rotation_vector(t.linear());
  for (int i = 0; i < 3; ++i) pose.rotation[static_cast<std::size_t>(i)] = r[i];
  return pose;
}

Transform from_pose(const Pose& pose) {
  return make_transform(Vec3d(pose.position[0], pose.position[1], pose.position[2]),
                        rotation_from_vector(Vec3d(pose.rotation[0], pose.rotation[1], pose.rotation[2])));
}

double yaw_of(const Pose& pose) {
  const Mat3d r = from_pose(pose).linear();
  return std::atan2(r(1, 0), r(0, 0));
}

// The yaw of top_down(yaw) nearest a gripper pose: from its y axis (the fingers'
// closing direction), which stays horizontal when the tool's x axis points down.
double gripper_yaw(const Pose& pose) {
  const Mat3d r = from_pose(pose).linear();
  return std::atan2(-r(0, 1), r(1, 1));
}

struct Aabb {
  Vec3d min, max;
};

Aabb world_aabb(const btCollisionObject* object) {
  btVector3 lo, hi;
  object->getCollisionShape()->getAabb(object->getWorldTransform(), lo, hi);
  return {Vec3d(lo.x(), lo.y(), lo.z()), Vec3d(hi.x(), hi.y(), hi.z())};
}

// xy half-diagonal of an object's own footprint (independent of its yaw).
double half_diagonal(const btCollisionObject* object) {
  btVector3 lo, hi;
  btTransform identity;
  identity.setIdentity();
  object->getCollisionShape()->getAabb(identity, lo, hi);
  return 0.5 * std::hypot(hi.x() - lo.x(), hi.y() - lo.y());
}

// Deterministic noise of an episode from its seed and index, never from global state.
std::mt19937_64 episode_rng(const EpisodeSpec& spec, std::uint64_t stream) {
  std::seed_seq seq{static_cast<std::uint32_t>(spec.seed), static_cast<std::uint32_t>(spec.seed >> 32),
                    static_cast<std::uint32_t>(spec.index), static_cast<std::uint32_t>(stream)};
  return std::mt19937_64(seq);
}

// ---- the scripted expert ------------------------------------------------------------

class PickPlaceExpert final : public Expert {
 public:
  explicit PickPlaceExpert(const PickPlaceTask& task) : task_(task) {}

  void reset(const EpisodeSpec&, std::uint64_t seed) override {
    std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
    const auto& d = task_.definition();
    strategy_ = d.strategies.at(std::uniform_int_distribution<std::size_t>(0, d.strategies.size() - 1)(rng));
    speed_ = std::uniform_real_distribution<double>(d.speed_min, d.speed_max)(rng);
    warp_ = std::uniform_real_distribution<double>(-0.6, 0.6)(rng);
    step_ = 0;
    plan_.clear();
  }

  Action act(const Observation& observation) override {
    if (plan_.empty()) build_plan(observation);
    // Time along the plan: a global speed scale and a smooth monotone warp
    // tau + a sin(2 pi tau) / (2 pi), |a| < 1, so the path is the same at any timing.
    const double seconds = static_cast<double>(++step_) / task_.info().control_hz;
    const double tau = std::min(1.0, seconds * speed_ / total_);
    const double warped = std::clamp(tau + warp_ * std::sin(2 * M_PI * tau) / (2 * M_PI), 0.0, 1.0);
    finished_ = tau >= 1.0;
    return sample(warped * total_);
  }

  std::string strategy() const override { return strategy_.name; }
  double speed_scale() const override { return speed_; }
  bool finished() const override { return finished_; }

 private:
  struct Keyframe {
    Vec3d position;
    double yaw;
    double gripper;
    double duration;  // seconds at speed 1 to reach this keyframe from the previous one
  };

  void build_plan(const Observation& observation) {
    const auto& d = task_.definition();
    const Pose& source = observation.objects.at(0).pose;
    const Pose& target = observation.objects.at(1).pose;
    const Transform source_frame = from_pose(source);
    const double source_yaw = yaw_of(source);
    const Vec3d grasp = source_frame * Vec3d(d.grasp_along, 0, 0) + Vec3d(0, 0, d.grasp_height);
    // The source rests on the target's top (or the basket's floor) after a short drop.
    const double place_z = task_.target_support_height() + d.source_rest_z + d.grasp_height + d.release_clearance;
    const Vec3d grasp_offset = source_frame.linear() * Vec3d(d.grasp_along, 0, 0);
    const Vec3d place(target.position[0] + grasp_offset.x(), target.position[1] + grasp_offset.y(), place_z);
    const double start_yaw = gripper_yaw(observation.proprio.end_effector);
    const double yaw = nearest_equivalent_yaw(source_yaw + d.grasp_yaw_offset, d.grasp_symmetry, start_yaw);
    const double lift = strategy_.lift_height;
    const Vec3d start(observation.proprio.end_effector.position[0], observation.proprio.end_effector.position[1],
                      observation.proprio.end_effector.position[2]);
    // The via-point: halfway to the point above the grasp, moved sideways.
    const Vec3d above_grasp = grasp + Vec3d(0, 0, lift);
    Vec3d along = above_grasp - start;
    along.z() = 0;
    const Vec3d left = along.norm() > 1e-6 ? Vec3d(-along.y(), along.x(), 0).normalized() : Vec3d(0, 1, 0);
    Vec3d via = 0.5 * (start + above_grasp) + strategy_.approach_side * d.approach_offset * left;
    via.z() = above_grasp.z();
    const double via_yaw = start_yaw + 0.5 * wrap_angle(yaw - start_yaw);
    plan_ = {{start, start_yaw, 1, 0},
             {via, via_yaw, 1, 0.8},
             {above_grasp, yaw, 1, 0.8},
             {grasp, yaw, 1, 1.0},
             {grasp, yaw, -1, 0.6},
             {grasp + Vec3d(0, 0, lift), yaw, -1, 0.8},
             {place + Vec3d(0, 0, lift), yaw, -1, 1.6},
             {place, yaw, -1, 0.8},
             {place, yaw, 1, 0.8},
             {place + Vec3d(0, 0, 0.06), yaw, 1, 0.6}};
    total_ = 0;
    for (const auto& k : plan_) total_ += k.duration;
  }

  Action sample(double t) const {
    std::size_t i = 1;
    double begin = 0;
    while (i + 1 < plan_.size() && t > begin + plan_[i].duration) begin += plan_[i++].duration;
    const Keyframe& a = plan_[i - 1];
    const Keyframe& b = plan_[i];
    const double s = b.duration > 0 ? std::clamp((t - begin) / b.duration, 0.0, 1.0) : 1.0;
    const double smooth = s * s * (3 - 2 * s);  // ease in and out
    const Vec3d p = a.position + smooth * (b.position - a.position);
    const double yaw = a.yaw + smooth * wrap_angle(b.yaw - a.yaw);
    Action action;
    for (int k = 0; k < 3; ++k) action.position[static_cast<std::size_t>(k)] = p[k];
    const Vec3d r = rotation_vector(top_down(yaw));
    for (int k = 0; k < 3; ++k) action.rotation[static_cast<std::size_t>(k)] = r[k];
    // The gripper is commanded from the start of a segment that changes it, so a fast
    // timing cannot skip the close (or release) between two 5 Hz samples.
    action.gripper = t > begin ? b.gripper : a.gripper;
    return action;
  }

  const PickPlaceTask& task_;
  ExpertStrategy strategy_;
  double speed_ = 1, warp_ = 0, total_ = 1;
  int step_ = 0;
  bool finished_ = false;
  std::vector<Keyframe> plan_;
};

}  // namespace

double nearest_equivalent_yaw(double yaw, double period, double reference) {
  if (!(period > 0)) throw std::invalid_argument("nearest_equivalent_yaw: the period must be positive");
  const double turns = std::round(wrap_angle(reference - yaw) / period);
  return wrap_angle(yaw + turns * period);
}


double parameter(const EpisodeSpec& spec, const std::string& name) {
  for (const auto& p : spec.parameters) {
    if (p.name == name) return p.value;
  }
  throw std::invalid_argument("episode of task '" + spec.task + "' has no parameter '" + name + "'");
}

std::vector<EpisodeSpec> corner_pair_grid(const std::string& task, const Vec3d& centre, double half_edge,
                                          const std::vector<double>& yaws, std::uint32_t first_index) {
  const std::vector<Vec3d> corners = {centre + Vec3d(-half_edge, -half_edge, 0), centre + Vec3d(-half_edge, half_edge, 0),
                                      centre + Vec3d(half_edge, half_edge, 0), centre + Vec3d(half_edge, -half_edge, 0)};
  std::vector<EpisodeSpec> grid;
  for (double yaw : yaws) {
    for (std::size_t s = 0; s < corners.size(); ++s) {
      for (std::size_t t = 0; t < corners.size(); ++t) {
        if (s == t) continue;
        EpisodeSpec spec;
        spec.task = task;
        spec.index = first_index + static_cast<std::uint32_t>(grid.size());
        spec.parameters = {{"source_x", corners[s].x()}, {"source_y", corners[s].y()}, {"source_yaw", yaw},
                           {"target_x", corners[t].x()}, {"target_y", corners[t].y()}, {"target_yaw", 0.0}};
        grid.push_back(spec);
      }
    }
  }
  return grid;
}

namespace {

const double kDemoBoxMargin = 0.03;

// The extent of every grid configuration's `object` ("source" or "target") position.
Eigen::Vector4d box_around_grid(const std::vector<EpisodeSpec>& grid, const std::string& object, double margin) {
  if (grid.empty()) throw std::invalid_argument("task definition: the grid is empty, so no demo box can surround it");
  Eigen::Vector4d box(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                      -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity());
  for (const auto& spec : grid) {
    const double x = parameter(spec, object + "_x"), y = parameter(spec, object + "_y");
    box = {std::min(box[0], x), std::min(box[1], y), std::max(box[2], x), std::max(box[3], y)};
  }
  return box + Eigen::Vector4d(-margin, -margin, margin, margin);
}

}  // namespace

PickPlaceTask::PickPlaceTask(PickPlaceDefinition definition) : definition_(std::move(definition)) {
  max_steps_ = definition_.max_steps;
  if (!definition_.source_box) definition_.source_box = box_around_grid(definition_.grid, "source", kDemoBoxMargin);
  if (!definition_.target_box) definition_.target_box = box_around_grid(definition_.grid, "target", kDemoBoxMargin);
}

PickPlaceTask::~PickPlaceTask() = default;

ConfigSchema PickPlaceTask::config_schema() const {
  ConfigSchema schema;
  schema.real("control_hz", 5.0, 0.5, 100.0, "policy actions per second");
  schema.real("physics_hz", 500.0, 50.0, 5000.0, "physics steps per second (a multiple of control_hz)");
  schema.integer("max_steps", definition_.max_steps, 1.0, 10000.0, "control steps per episode");
  schema.integer("image_size", 0, 0.0, 1024.0, "square RGB observation size in pixels (0: state only)");
  schema.boolean("wrist_camera", false,
                 "also render the camera on the gripper (eye_in_hand_rgb) at image_size; needs image_size > 0");
  return schema;
}

void PickPlaceTask::configure(const Config& config) {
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
  if (wrist_camera_ && image_size_ == 0) {
    throw ConfigError("wrist_camera", "wrist_camera=true renders at image_size, which is 0 (state only); set image_size "
                                      "> 0 or wrist_camera=false");
  }
}

TaskInfo PickPlaceTask::info() const {
  TaskInfo info;
  info.name = definition_.name;
  info.instruction = definition_.instruction;
  info.control_hz = control_hz_;
  info.physics_hz = physics_hz_;
  info.max_steps = max_steps_;
  info.observation = {image_size_ > 0, image_size_, image_size_, {"source", "target"}, wrist_camera_};
  return info;
}

std::vector<EpisodeSpec> PickPlaceTask::episodes() const { return definition_.grid; }

EpisodeSpec PickPlaceTask::random_episode(std::uint64_t seed) const {
  std::mt19937_64 rng(seed * 0x2545F4914F6CDD1DULL + 17);
  auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  const auto& s = *definition_.source_box;
  const auto& t = *definition_.target_box;
  double sx, sy, tx, ty;
  do {
    sx = uniform(s[0], s[2]);
    sy = uniform(s[1], s[3]);
    tx = uniform(t[0], t[2]);
    ty = uniform(t[1], t[3]);
  } while (std::hypot(sx - tx, sy - ty) < definition_.min_separation);
  const double yaw = definition_.source_yaws.at(
                         std::uniform_int_distribution<std::size_t>(0, definition_.source_yaws.size() - 1)(rng)) +
                     uniform(-0.3, 0.3);
  EpisodeSpec spec;
  spec.task = definition_.name;
  spec.index = 1000000;  // not a grid episode
  spec.seed = seed;
  spec.parameters = {{"source_x", sx}, {"source_y", sy}, {"source_yaw", yaw},
                     {"target_x", tx}, {"target_y", ty}, {"target_yaw", 0.0}};
  return spec;
}

double PickPlaceTask::target_support_height() const {
  const btCollisionObject* target = world_->object("target").collider();
  const Aabb box = world_aabb(target);
  return definition_.below_rim_ok ? box.min.z() + 0.005 : box.max.z();
}

Observation PickPlaceTask::reset(const EpisodeSpec& episode) {
  if (robot_.links.empty()) {
    robot_ = load_urdf(asset_path("robots/widowx250/widowx250.urdf"));
    table_ = load_urdf(asset_path("scene/table.urdf"));
    source_ = load_urdf(asset_path(definition_.source_asset));
    target_ = load_urdf(asset_path(definition_.target_asset));
    // Our own assets must be fully simulated: anything the loader could only warn about is an error here.
    for (const UrdfModel* model : {&robot_, &table_, &source_, &target_}) {
      if (!model->warnings.empty()) throw UrdfError(model->warnings.front());
    }
  }
  if (episode.task != definition_.name) {
    throw std::invalid_argument("episode is for task '" + episode.task + "', not '" + definition_.name + "'");
  }
  std::mt19937_64 noise = episode_rng(episode, 1);
  auto jitter = [&](double amplitude) { return std::uniform_real_distribution<double>(-amplitude, amplitude)(noise); };
  const double sx = parameter(episode, "source_x") + jitter(0.004), sy = parameter(episode, "source_y") + jitter(0.004);
  const double syaw = parameter(episode, "source_yaw") + jitter(0.05);
  const double tx = parameter(episode, "target_x") + jitter(0.004), ty = parameter(episode, "target_y") + jitter(0.004);
  const double tyaw = parameter(episode, "target_yaw");

  WorldOptions options;
  options.physics_hz = physics_hz_;
  world_ = std::make_unique<World>(options);
  world_->add_object("table", table_, Transform::Identity(), {}, true);
  auto& arm = world_->add_articulated("robot", robot_, Transform::Identity(), true);
  controller_ = std::make_unique<ArmController>(*world_, arm, widowx_arm_spec());
  controller_->reset(widowx_home_pose(), 1.0);
  SurfaceMaterial source_material = definition_.source_material;
  SurfaceMaterial target_material = definition_.target_material;

  // Evaluation shifts, drawn from the episode seed.
  std::mt19937_64 shift_rng = episode_rng(episode, 2);
  auto shift_draw = [&](double amplitude) {
    return std::uniform_real_distribution<double>(-amplitude, amplitude)(shift_rng);
  };
  const double m = std::clamp(episode.shift.magnitude, 0.0, 1.0);
  lighting_ = Lighting{};
  table_colour_ = Vec4d(0.62, 0.48, 0.33, 1);
  table_checker_size_ = 0.0;
  camera_ = Camera{};
  Vec3d eye(0.75, -0.45, 0.55), look(0.3, 0.0, 0.02);
  switch (episode.shift.kind) {
    case ShiftKind::visual:
      table_colour_.head<3>() = (table_colour_.head<3>() + m * Vec3d(shift_draw(0.4), shift_draw(0.4), shift_draw(0.4)))
                                    .cwiseMax(0.05).cwiseMin(0.95);
      lighting_.background = (lighting_.background + m * Vec3d(shift_draw(0.4), shift_draw(0.4), shift_draw(0.4)))
                                 .cwiseMax(0.0).cwiseMin(1.0);
      lighting_.direction = Vec3d(shift_draw(1.0), shift_draw(1.0), 1.0);
      // A checkered table cloth of random cell size and second colour.
      table_checker_size_ = m > 0 ? 0.03 + 0.05 * (0.5 + 0.5 * shift_draw(1.0)) : 0.0;
      table_checker_.head<3>() = (table_colour_.head<3>() + Vec3d(shift_draw(0.5), shift_draw(0.5), shift_draw(0.5)))
                                     .cwiseMax(0.0).cwiseMin(1.0);
      lighting_.intensity *= 1.0 + m * shift_draw(0.5);
      break;
    case ShiftKind::camera:
      eye += m * Vec3d(shift_draw(0.08), shift_draw(0.08), shift_draw(0.05));
      look += m * Vec3d(shift_draw(0.03), shift_draw(0.03), 0.0);
      break;
    case ShiftKind::dynamics:
      source_material.friction *= 1.0 + m * shift_draw(0.5);
      break;
    case ShiftKind::none:
      break;
  }
  camera_.pose = Camera::look_at(eye, look);

  const Transform source_pose = make_transform(Vec3d(sx, sy, definition_.source_rest_z),
                                               Eigen::AngleAxisd(syaw, Vec3d::UnitZ()).toRotationMatrix());
  auto& source = world_->add_object("source", source_, source_pose, source_material);
  if (episode.shift.kind == ShiftKind::dynamics) source.set_mass(source.mass() * (1.0 + m * shift_draw(0.5)));
  world_->add_object("target", target_,
                     make_transform(Vec3d(tx, ty, definition_.target_rest_z),
                                    Eigen::AngleAxisd(tyaw, Vec3d::UnitZ()).toRotationMatrix()),
                     target_material, definition_.target_static);
  for (int i = 0; i < 10; ++i) world_->step();  // let contacts settle
  steps_ = 0;
  grasped_ = false;
  resting_steps_ = 0;
  return observe();
}

Observation PickPlaceTask::observe() {
  Observation observation;
  observation.instruction = definition_.instruction;
  const Transform tool = controller_->tool_pose();
  observation.proprio.end_effector = to_pose(tool);
  observation.proprio.gripper = controller_->gripper_state();
  observation.proprio.joint_positions = controller_->all_joint_positions();
  observation.objects = {{"source", to_pose(world_->object("source").pose())},
                         {"target", to_pose(world_->object("target").pose())}};
  if (image_size_ > 0) observation.rgb = render(image_size_, image_size_);
  // The robot stands at the world origin, so its base frame is the world's.
  if (wrist_camera_) observation.wrist_rgb = render_from(wrist_camera(tool, image_size_, image_size_));
  return observation;
}

Image PickPlaceTask::render(int width, int height) { return render_from(camera_.resized(width, height)); }

Image PickPlaceTask::render_from(const Camera& camera) {
  if (!world_) throw std::logic_error("render() before reset()");
  if (!renderer_) {
    if (!renderer_error_.empty()) throw std::runtime_error(renderer_error_);
    renderer_ = Renderer::create(renderer_error_);
    if (!renderer_) throw std::runtime_error(renderer_error_);
  }
  auto items = draw_items(*world_);
  const Geometry* table_top = world_->object("table").model().links[0].visuals.empty()
                                  ? nullptr
                                  : &world_->object("table").model().links[0].visuals[0].geometry;
  for (auto& item : items) {
    if (item.geometry == table_top) {
      item.rgba = table_colour_;
      item.checker_size = table_checker_size_;
      item.checker_rgba = table_checker_;
    }
  }
  const RgbImage frame = renderer_->render(items, camera, lighting_);
  return Image{frame.width, frame.height, frame.rgb};
}

StepResult PickPlaceTask::evaluate() {
  StepResult result;
  const btCollisionObject* source = world_->object("source").collider();
  const btCollisionObject* target = world_->object("target").collider();
  const Aabb s = world_aabb(source), t = world_aabb(target);
  const Vec3d source_centre = 0.5 * (s.min + s.max);
  const Vec3d target_centre = 0.5 * (t.min + t.max);
  const double xy_distance = (source_centre - target_centre).head<2>().norm();
  const double gap = s.min.z() - t.max.z();
  bool touching_other = false, touching_target = false;
  std::string other;
  for (const auto& contact : world_->contacts(source)) {
    if (contact.other_body == "target") touching_target = true;
    else if (contact.other_body != "robot") touching_other = true, other = contact.other_body;
  }
  const bool inside = xy_distance <= half_diagonal(target) + 0.003;
  const bool above = gap <= definition_.gap_limit && (definition_.below_rim_ok ? s.min.z() >= t.min.z() - 0.005 : gap >= -0.01);
  const bool exclusive = !definition_.exclusive_contact || !touching_other;
  result.success = inside && above && exclusive;
  if (!inside) result.failure_reason = "not above target";
  else if (!exclusive) result.failure_reason = "touching " + other;
  else if (!above) result.failure_reason = gap > definition_.gap_limit ? "too high above target" : "below target";

  const bool released = controller_->gripper_state() > 0.5 && controller_->finger_contacts("source").empty();
  const bool resting = touching_target && world_->object("source").linear_velocity().norm() < 0.05;
  resting_steps_ = result.success && released && resting ? resting_steps_ + 1 : 0;
  result.success_strict = resting_steps_ >= 3;
  result.diagnostics = {{"xy_distance", xy_distance}, {"gap", gap}, {"gripper", controller_->gripper_state()},
                        {"resting_steps", static_cast<double>(resting_steps_)}};
  return result;
}

StepResult PickPlaceTask::step(const Action& action) {
  if (!world_) throw std::logic_error("step() before reset()");
  const int physics_steps = static_cast<int>(std::lround(physics_hz_ / control_hz_));
  const ControlReport report =
      controller_->apply(Vec3d(action.position[0], action.position[1], action.position[2]),
                         Vec3d(action.rotation[0], action.rotation[1], action.rotation[2]), action.gripper, physics_steps);
  ++steps_;
  const GraspState grasp = controller_->grasp("source");
  grasped_ = grasped_ || grasp.grasped;
  StepResult result = evaluate();
  result.grasped = grasped_;
  result.done = steps_ >= max_steps_;
  result.diagnostics.push_back({"ik_position_error", report.position_error});
  result.diagnostics.push_back({"ik_rotation_error", report.rotation_error});
  result.diagnostics.push_back({"left_finger_touching", grasp.left_touching ? 1.0 : 0.0});
  result.diagnostics.push_back({"right_finger_touching", grasp.right_touching ? 1.0 : 0.0});
  result.observation = observe();
  return result;
}

std::unique_ptr<Expert> PickPlaceTask::expert() { return std::make_unique<PickPlaceExpert>(*this); }

}  // namespace gambench::sim
