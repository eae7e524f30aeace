#include "policy_core/episode_observations.hpp"

namespace gambench::policy_core {

void EpisodeObservations::reset() {
  last_images_ = torch::Tensor();
  last_wrist_images_ = torch::Tensor();
}

ObservationTensors EpisodeObservations::next(const Observation& observation) {
  ObservationTensors out = observation_tensors({&observation}, with_images_, with_wrist_images_);
  if (!with_previous_frames_ || !out.images.defined()) return out;
  out.previous_images = last_images_.defined() ? last_images_ : out.images;
  last_images_ = out.images;
  if (out.wrist_images.defined()) {
    out.previous_wrist_images = last_wrist_images_.defined() ? last_wrist_images_ : out.wrist_images;
    last_wrist_images_ = out.wrist_images;
  }
  return out;
}

}  // namespace gambench::policy_core
