// The observation frame and the chunk anchor: a factor every policy takes, with or
// without SAF, so that an ablation row can differ from another in SAF alone.
//
// frame.observations: gripper (only the features unchanged when the scene moves in the
// table plane or turns about the vertical) or world (all of them).
// frame.anchor: pose (chunks relative to the observed end-effector pose), position
// (SAF only: the regressed frame with its origin moved onto the observed position) or
// none (absolute chunks, or SAF's regressed frame as predicted).
#pragma once

#include <gambench/config.hpp>
#include <gambench/types.hpp>
#include <torch/torch.h>

namespace gambench::policy_core {

enum class ChunkAnchor { pose, position, none };

struct FrameOptions {
  bool gripper_observations = true;
  ChunkAnchor anchor = ChunkAnchor::pose;
  // Chunks start with the observed end-effector pose (waypoint 0), which decoding uses.
  bool anchored() const { return anchor != ChunkAnchor::none; }
};

// frame.observations and frame.anchor, defaults gripper and pose; `position` is a
// choice only when `saf` (without SAF there is no regressed frame to move).
void add_frame_keys(ConfigSchema& schema, bool saf);

// The options a config sets. Gripper-frame observations say nothing of where the arm is,
// so they need the pose anchor: any other anchor is a ConfigError on frame.observations.
FrameOptions frame_options(const Config& config);

// Without SAF, the pose anchor expresses a chunk in the observed pose's heading frame:
// translated to the end effector and turned about the vertical by its heading yaw (the
// yaw gripper-frame observations are measured in), gripper commands unchanged.
// `chunks` (N, 1 + T, 7) start with the observed pose as waypoint 0 (SampleOptions::
// start_at_observed_pose); the result (N, T, 7) holds the T waypoints after it.
torch::Tensor chunks_relative_to_first_pose(const torch::Tensor& chunks);
// The inverse: `relative` (N, T, 7) back to world waypoints for observed `poses` (N, 6),
// position and rotation vector.
torch::Tensor chunks_from_pose_frame(const torch::Tensor& relative, const torch::Tensor& poses);

// The observed end-effector pose as a (1, 6) float64 tensor: position, rotation vector.
torch::Tensor observed_pose(const Observation& observation);

}  // namespace gambench::policy_core
