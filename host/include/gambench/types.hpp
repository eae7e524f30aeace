// Value types that cross the plugin boundary. Plain structs of standard types only:
// no Bullet, libtorch or TOML type ever appears here.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "gambench/abi.hpp"

namespace gambench::inline GAMBENCH_ABI_NAMESPACE {

using Vec3 = std::array<double, 3>;

// A named scalar: diagnostics, metrics and task-specific episode parameters.
struct NamedValue {
  std::string name;
  double value = 0.0;
};

// A rigid pose; orientation as a rotation vector (axis * angle, radians).
struct Pose {
  Vec3 position{0.0, 0.0, 0.0};
  Vec3 rotation{0.0, 0.0, 0.0};
};

// An RGB frame, row-major, top row first, 3 bytes per pixel.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;

  bool empty() const { return rgb.empty(); }
};

struct Proprio {
  Pose end_effector;                    // in the robot base frame
  double gripper = 1.0;                 // normalised opening: 1 open, -1 closed
  std::vector<double> joint_positions;  // arm joints then fingers, radians / metres
};

struct ObjectState {
  std::string name;
  Pose pose;  // in the robot base frame
};

struct Observation {
  Image rgb;        // empty in state-only mode or where rendering is unavailable
  Image wrist_rgb;  // the gripper camera's frame, where the task renders one
  Proprio proprio;
  std::vector<ObjectState> objects;
  std::string instruction;
};

// An absolute end-effector target in the robot base frame.
struct Action {
  Vec3 position{0.0, 0.0, 0.0};
  Vec3 rotation{0.0, 0.0, 0.0};  // rotation vector
  double gripper = 1.0;          // executed as open if >= 0, closed if < 0
};

using ActionChunk = std::vector<Action>;

enum class ShiftKind : std::uint32_t { none = 0, visual = 1, camera = 2, dynamics = 3 };

// An evaluation distribution shift; its concrete values are drawn by the task from
// the episode seed, so (kind, magnitude, seed) determine the shifted scene.
struct Shift {
  ShiftKind kind = ShiftKind::none;
  double magnitude = 0.0;
};

// One evaluation or demonstration episode, reproducible from its fields alone.
struct EpisodeSpec {
  std::string task;
  std::uint32_t index = 0;                // position in the task's grid
  std::uint64_t seed = 0;                 // noise seed (initial jitter, shift draw)
  std::vector<NamedValue> parameters;     // task-specific: positions, yaws
  Shift shift;
};

// What a policy learns about the episode it is about to act in.
struct EpisodeInfo {
  std::string task;
  std::string instruction;
  std::uint64_t seed = 0;  // seeds the policy's sampling noise
  double control_hz = 5.0;
  int max_steps = 0;
};

struct StepResult {
  Observation observation;
  bool grasped = false;         // grasped at any step of the episode so far
  bool success = false;         // SimplerEnv's rule, evaluated at this step
  bool success_strict = false;  // released and resting on the target
  bool done = false;            // max steps reached
  int stages_completed = 0;     // of the goal's ordered stages, how many are complete
  int stages = 1;               // how many the goal has
  std::string failure_reason;   // why success is false, e.g. "not above target"
  std::vector<NamedValue> diagnostics;
};

struct ObservationSpec {
  bool rgb = false;
  int image_width = 0;
  int image_height = 0;
  std::vector<std::string> objects;
  bool wrist_rgb = false;  // a gripper camera's frame too, at the same size
};

struct TaskInfo {
  std::string name;
  std::string instruction;
  double control_hz = 5.0;
  double physics_hz = 500.0;
  int max_steps = 60;
  ObservationSpec observation;
};

}  // namespace gambench::inline GAMBENCH_ABI_NAMESPACE
