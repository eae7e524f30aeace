#include "policy_core/chunk_frame.hpp"

#include "policy_core/rotation.hpp"
#include "policy_core/saf.hpp"

namespace gambench::policy_core {

using torch::indexing::Slice;

void add_frame_keys(ConfigSchema& schema, bool saf) {
  schema.choice("frame.observations", "gripper", {"gripper", "world"},
                "the observation features the model sees: gripper: only those unchanged when the scene moves or turns "
                "about the vertical (heights, the gripper's opening, each object's offset and yaw in the gripper's "
                "heading frame), so that with frame.anchor=pose the whole policy moves and turns with the scene; or "
                "world: all of them (needed by the other anchors)");
  if (saf) {
    schema.choice("frame.anchor", "pose", {"pose", "position", "none"},
                  "chunks start with the observed end-effector pose, and decoding puts canonical waypoint 0 on it: "
                  "pose takes U from that waypoint's orientation and sigma from the Modulation head; position takes "
                  "U and sigma from the head and only mu from the pose; none decodes with the head's mu, U and sigma");
  } else {
    schema.choice("frame.anchor", "pose", {"pose", "none"},
                  "pose: chunks are learnt and decoded relative to the observed end-effector pose (translated to it "
                  "and turned about the vertical by its heading); none: absolute chunks in the world frame");
  }
}

FrameOptions frame_options(const Config& config) {
  FrameOptions options;
  options.gripper_observations = config.string("frame.observations") == "gripper";
  const std::string anchor = config.string("frame.anchor");
  options.anchor = anchor == "pose" ? ChunkAnchor::pose : anchor == "position" ? ChunkAnchor::position : ChunkAnchor::none;
  if (options.gripper_observations && options.anchor != ChunkAnchor::pose) {
    throw ConfigError("frame.observations", "frame.observations=gripper needs frame.anchor=pose (it is '" + anchor +
                                                "'); set frame.observations=world to use another anchor");
  }
  return options;
}

namespace {

// (N, 3, 3) rotations about the vertical by each pose's heading yaw.
torch::Tensor heading_rotations(const torch::Tensor& rotvecs) {
  const auto yaw = heading_yaw(rotvec_to_matrix(rotvecs));
  const auto c = torch::cos(yaw), s = torch::sin(yaw), zero = torch::zeros_like(yaw), one = torch::ones_like(yaw);
  return torch::stack({c, -s, zero, s, c, zero, zero, zero, one}, -1).view({-1, 3, 3});
}

// Waypoints (N, T, 7) with positions p -> turn (p - origin) + offset and rotations
// R -> turn R; `turn` (N, 3, 3).
torch::Tensor moved_waypoints(const torch::Tensor& waypoints, const torch::Tensor& turn, const torch::Tensor& origin,
                              const torch::Tensor& offset) {
  const auto positions = waypoints.index({Slice(), Slice(), Slice(0, 3)}) - origin.unsqueeze(1);
  const auto turned = torch::matmul(positions, turn.transpose(1, 2)) + offset.unsqueeze(1);
  const auto rotations = torch::matmul(turn.unsqueeze(1), rotvec_to_matrix(waypoints.index({Slice(), Slice(), Slice(3, 6)})));
  return torch::cat({turned, matrix_to_rotvec(rotations), waypoints.index({Slice(), Slice(), Slice(6, 7)})}, -1);
}

void check_waypoints(const torch::Tensor& chunks, int64_t least_length, const char* function) {
  if (chunks.dim() != 3 || chunks.size(2) != kWaypointDims || chunks.size(1) < least_length) {
    throw std::invalid_argument(std::string(function) + ": expected (N, T, 7) waypoints with T >= " +
                                std::to_string(least_length) + ", got " + c10::str(chunks.sizes()));
  }
}

}  // namespace

torch::Tensor chunks_relative_to_first_pose(const torch::Tensor& chunks) {
  check_waypoints(chunks, 2, "chunks_relative_to_first_pose");
  const auto x = chunks.to(torch::kFloat64);
  const auto first = x.select(1, 0);
  const auto turn = heading_rotations(first.index({Slice(), Slice(3, 6)})).transpose(1, 2);
  const auto origin = first.index({Slice(), Slice(0, 3)});
  return moved_waypoints(x.narrow(1, 1, x.size(1) - 1), turn, origin, torch::zeros_like(origin))
      .to(chunks.scalar_type());
}

torch::Tensor chunks_from_pose_frame(const torch::Tensor& relative, const torch::Tensor& poses) {
  check_waypoints(relative, 1, "chunks_from_pose_frame");
  if (poses.dim() != 2 || poses.size(0) != relative.size(0) || poses.size(1) != 6) {
    throw std::invalid_argument("chunks_from_pose_frame: expected (" + std::to_string(relative.size(0)) +
                                ", 6) poses, got " + c10::str(poses.sizes()));
  }
  const auto p = poses.to(torch::kFloat64);
  const auto turn = heading_rotations(p.index({Slice(), Slice(3, 6)}));
  const auto origin = p.index({Slice(), Slice(0, 3)});
  return moved_waypoints(relative.to(torch::kFloat64), turn, torch::zeros_like(origin), origin)
      .to(relative.scalar_type());
}

torch::Tensor observed_pose(const Observation& observation) {
  const Pose& ee = observation.proprio.end_effector;
  return torch::tensor({ee.position[0], ee.position[1], ee.position[2], ee.rotation[0], ee.rotation[1], ee.rotation[2]},
                       torch::kFloat64)
      .view({1, 6});
}

}  // namespace gambench::policy_core
