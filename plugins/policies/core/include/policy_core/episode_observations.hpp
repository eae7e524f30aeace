// What a policy's act() hands its encoder: the observation as tensors and, for a
// policy trained on two frames per camera, the frames of its previous act() call in
// the episode. At an episode's first call there is no previous call, so its own frames
// stand in, as training does for a demo's first steps.
#pragma once

#include <gambench/types.hpp>

#include "policy_core/samples.hpp"

namespace gambench::policy_core {

class EpisodeObservations final {
 public:
  EpisodeObservations() = default;
  EpisodeObservations(bool with_images, bool with_wrist_images, bool with_previous_frames)
      : with_images_(with_images), with_wrist_images_(with_wrist_images), with_previous_frames_(with_previous_frames) {}

  // A new episode: the frames kept from the last one are dropped.
  void reset();
  // The observation as a batch of one, with the previous call's frames where the policy
  // reads them; keeps this call's frames for the next.
  ObservationTensors next(const Observation& observation);

 private:
  bool with_images_ = false, with_wrist_images_ = false, with_previous_frames_ = false;
  torch::Tensor last_images_, last_wrist_images_;
};

}  // namespace gambench::policy_core
