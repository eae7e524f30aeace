// What act() hands the encoder across an episode: the previous call's frames where
// the policy reads two per camera, its own frames at an episode's first call.
#include <gtest/gtest.h>

#include "policy_core/episode_observations.hpp"

namespace gambench::policy_core {
namespace {

// A 4x4 observation whose scene frame is filled with `scene` and wrist frame with `wrist`.
Observation filled(std::uint8_t scene, std::uint8_t wrist) {
  Observation o;
  o.proprio.end_effector = {{0.1, 0.0, 0.2}, {0.0, 0.5, 0.0}};
  o.objects = {{"spoon", {{0.3, 0.2, 0.05}, {0.0, 0.0, 0.0}}}};
  o.instruction = "put the spoon on the towel";
  o.rgb = {4, 4, std::vector<std::uint8_t>(4 * 4 * 3, scene)};
  o.wrist_rgb = {4, 4, std::vector<std::uint8_t>(4 * 4 * 3, wrist)};
  return o;
}

int value_of(const torch::Tensor& frames) { return frames.flatten()[0].item<int>(); }

TEST(EpisodeObservations, ThePreviousFramesAreThoseOfTheLastCallAndAnEpisodeStartsWithItsOwn) {
  EpisodeObservations observed(true, true, true);
  const ObservationTensors first = observed.next(filled(10, 20));
  EXPECT_TRUE(torch::equal(first.previous_images, first.images));
  EXPECT_TRUE(torch::equal(first.previous_wrist_images, first.wrist_images));
  const ObservationTensors second = observed.next(filled(11, 21));
  EXPECT_EQ(value_of(second.images), 11);
  EXPECT_EQ(value_of(second.previous_images), 10);
  EXPECT_EQ(value_of(second.wrist_images), 21);
  EXPECT_EQ(value_of(second.previous_wrist_images), 20);
  EXPECT_EQ(value_of(observed.next(filled(12, 22)).previous_images), 11);
  observed.reset();
  const ObservationTensors restarted = observed.next(filled(13, 23));
  EXPECT_EQ(value_of(restarted.previous_images), 13);
  EXPECT_EQ(value_of(restarted.previous_wrist_images), 23);
}

TEST(EpisodeObservations, OneFramePerCameraOrNoneCarriesNoPreviousFrames) {
  EpisodeObservations one_frame(true, true, false);
  one_frame.next(filled(10, 20));
  const ObservationTensors later = one_frame.next(filled(11, 21));
  EXPECT_EQ(value_of(later.images), 11);
  EXPECT_FALSE(later.previous_images.defined());
  EXPECT_FALSE(later.previous_wrist_images.defined());
  EpisodeObservations state(false, false, true);
  const ObservationTensors objects = state.next(filled(10, 20));
  EXPECT_FALSE(objects.images.defined());
  EXPECT_FALSE(objects.previous_images.defined());
  EXPECT_EQ(objects.objects.size(1), 1);
}

TEST(EpisodeObservations, WithoutTheWristCameraOnlyTheSceneFramesAreKept) {
  EpisodeObservations observed(true, false, true);
  observed.next(filled(10, 20));
  const ObservationTensors second = observed.next(filled(11, 21));
  EXPECT_EQ(value_of(second.previous_images), 10);
  EXPECT_FALSE(second.wrist_images.defined());
  EXPECT_FALSE(second.previous_wrist_images.defined());
}

}  // namespace
}  // namespace gambench::policy_core
