// Training samples from demonstrations: for every step, the observation
// as tensors (proprio, object states, instruction tokens, and the frame in rgb mode)
// and the next `horizon` absolute waypoints (held at the demo's end), optionally
// re-timed by speed jitter and preceded by the observed end-effector pose; and the
// normalisation statistics saved with a model.
#pragma once

#include <algorithm>
#include <array>
#include <gambench/dataset.hpp>
#include <random>
#include <torch/torch.h>

namespace gambench::policy_core {

inline constexpr int64_t kProprioDims = 10;  // end effector position 3, rotation 6-D 6, gripper 1
// Position 3, yaw as cos/sin 2, position relative to the end effector 3: the offset
// to the gripper is what reaching needs, and learning it as a difference of two
// absolute inputs left centimetres of error. Then the same offset 3 and the yaw
// relative to the gripper's heading 2 (cos/sin), in the gripper's heading frame (the
// frame SAF's heading axes decode in): a chunk's canonical shape depends on these, and
// rotating a world offset by the gripper's yaw is a product the network would have to
// learn from 200 demos.
inline constexpr int64_t kObjectDims = 13;
// The features that stay the same when the whole scene moves in the table plane or
// turns about the vertical: the end effector's height and the gripper's opening; each
// object's height, its offset in the gripper's heading frame and its relative yaw.
inline constexpr std::array<int64_t, 2> kProprioGripperFrameFeatures{2, 9};
inline constexpr std::array<int64_t, 6> kObjectGripperFrameFeatures{2, 8, 9, 10, 11, 12};
static_assert(std::ranges::all_of(kProprioGripperFrameFeatures, [](int64_t i) { return i >= 0 && i < kProprioDims; }) &&
                  std::ranges::all_of(kObjectGripperFrameFeatures, [](int64_t i) { return i >= 0 && i < kObjectDims; }),
              "a gripper-frame feature index lies outside its layout");
inline constexpr int64_t kInstructionTokens = 12;
inline constexpr int64_t kInstructionVocabulary = 512;  // hashed word buckets; 0 pads

// Words of an instruction, lower-cased, hashed into [1, vocabulary) and padded with 0:
// no vocabulary file to ship, and the same instruction always gives the same tokens.
std::vector<int64_t> instruction_tokens(const std::string& instruction);

struct ObservationTensors {
  torch::Tensor proprio;      // (N, 10) float32
  torch::Tensor objects;      // (N, O, 13) float32
  torch::Tensor instruction;  // (N, 12) int64
  torch::Tensor images;       // (N, H, W, 3) uint8; undefined in state mode
  torch::Tensor wrist_images; // (N, H, W, 3) uint8 of the gripper camera; undefined without it
  // With a history of two frames: each camera's frames of the policy's previous call,
  // shaped as the current ones; undefined otherwise.
  torch::Tensor previous_images, previous_wrist_images;

  int64_t size() const { return proprio.size(0); }
  ObservationTensors rows(const torch::Tensor& index) const;
};

// Every frame moved by its own whole-pixel offset of up to `max_shift` in x and in y,
// the border repeated into the gap (the random-shift augmentation of image policies
// trained on few demos); the wrist camera's frames get offsets of their own, drawn
// after the scene camera's. A previous frame moves with its current one: the camera is
// the same, only time differs. Only the frames change; offsets come from `generator`,
// and none is drawn when max_shift is 0 or there are no frames.
ObservationTensors with_shifted_frames(const ObservationTensors& observations, int64_t max_shift,
                                       at::Generator& generator);

// Throws std::invalid_argument when observations disagree on their object count, or
// when `with_images` (or `with_wrist_images`) and a frame of that camera is missing or
// of another size than the first.
ObservationTensors observation_tensors(const std::vector<const Observation*>& observations, bool with_images,
                                       bool with_wrist_images = false);

struct SampleSet {
  ObservationTensors observations;
  torch::Tensor chunks;  // (N, horizon [+1], 7) absolute waypoints
};

struct SampleOptions {
  int horizon = 30;
  double jitter_delta = 0;  // > 0: beta ~ U[-delta, delta] per sample, chunk resampled at alpha = e^beta
  bool with_images = false;
  bool with_wrist_images = false;  // the gripper camera's frames too
  // Waypoint 0 of every chunk is the observed end-effector pose (and gripper opening),
  // so a policy can decode its chunk relative to where the arm is.
  bool start_at_observed_pose = false;
  // Recovery samples: for every step where the gripper is open, `perturbed_copies` more
  // samples whose observed end-effector pose is moved (position by up to
  // perturb_position metres per axis, yaw about the vertical by up to perturb_yaw
  // radians, uniform), with the same future waypoints, the first few blended from the
  // moved pose back onto the demo's (kPerturbationBlendSteps). The scripted expert
  // follows a plan fixed at its first step, so the demos never show a gripper off its
  // path; a policy that drifts there (a wrist turned too little) was seen to hold the
  // wrong yaw rather than turn on. Objects and the frame stay as recorded.
  int perturbed_copies = 0;
  double perturb_position = 0;
  double perturb_yaw = 0;
  // > 0 (with frames): each sample also carries the frames of the step this many steps
  // earlier in its demo, or of step 0 near the start; what a policy that replans every
  // that many steps saw at its previous call, and at an episode's first call.
  int previous_frame_offset = 0;
};

inline constexpr int kPerturbationBlendSteps = 5;

// Every step of every demo, with randomness from `rng`.
SampleSet build_samples(const Dataset& data, const SampleOptions& options, std::mt19937_64& rng);

// Features are metres, unit cos/sin and gripper commands in [-1, 1]: 2 cm of spread is
// the least a feature is scaled up by. A feature that barely varies in the demos (a
// yaw that is always 0, a height) would otherwise be divided by ~0 and turn the small
// deviations of a closed-loop rollout into huge, out-of-distribution inputs.
inline constexpr double kInputStdFloor = 0.02;
// Targets: the floor only bounds the weight a constant output gets in the loss.
inline constexpr double kOutputStdFloor = 1e-3;

struct Normalizer {
  torch::Tensor mean, std;  // broadcastable to the data; std floored
  static Normalizer fit(const torch::Tensor& data, int64_t keep_last_dims, double std_floor);
  torch::Tensor apply(const torch::Tensor& x) const { return (x - mean) / std; }
  torch::Tensor invert(const torch::Tensor& x) const { return x * std + mean; }
  void write(torch::serialize::OutputArchive& archive, const std::string& name) const;
  void read(torch::serialize::InputArchive& archive, const std::string& name);
};

}  // namespace gambench::policy_core
