// The object probe: what it reads, the metres its error is in, that it can teach an
// encoder where an object is in a frame, and that at weight 0 it leaves training as
// it was.
#include <gtest/gtest.h>

#include <cmath>
#include <gambench/config.hpp>

#include "policy_core/object_probe.hpp"
#include "../../../support/expect_throws_message.hpp"

namespace gambench::policy_core {
namespace {

constexpr int64_t kWidth = 16;
constexpr int64_t kFrame = 16;

ImageEncoderOptions small_keypoint_cnn() {
  return {.pooling = ImagePooling::keypoints, .group_norm = true, .keypoints = 4, .channels = 8};
}

// n observations of two objects; object 0 moves in the table plane and is drawn as a
// white 3x3 square in a black frame where it is, object 1 stays put and is not drawn.
ObservationTensors scenes_of_a_moving_object(int64_t n) {
  torch::manual_seed(11);
  ObservationTensors o;
  o.proprio = torch::zeros({n, kProprioDims});
  o.objects = torch::zeros({n, 2, kObjectDims});
  o.instruction = torch::ones({n, kInstructionTokens}, torch::kLong);
  o.images = torch::zeros({n, kFrame, kFrame, 3}, torch::kUInt8);
  const auto xy = torch::rand({n, 2}) * 0.4 - 0.2;  // metres
  o.objects.select(1, 0).narrow(1, 0, 2).copy_(xy);
  o.objects.select(1, 1).select(1, 0).fill_(0.3);
  o.objects.select(1, 0).select(1, 3).fill_(1.0);  // cos of a yaw of 0
  o.objects.select(1, 1).select(1, 3).fill_(1.0);
  for (int64_t i = 0; i < n; ++i) {
    const auto column = static_cast<int64_t>(std::lround((xy[i][0].item<double>() + 0.2) / 0.4 * (kFrame - 3)));
    const auto row = static_cast<int64_t>(std::lround((xy[i][1].item<double>() + 0.2) / 0.4 * (kFrame - 3)));
    o.images[i].narrow(0, row, 3).narrow(1, column, 3).fill_(255);
  }
  return o;
}

TEST(ObjectProbe, ReadsTheObservationTokensOfTheContextAndNoOthers) {
  ObjectProbe probe(kWidth, 3, 2);
  const auto context = torch::randn({4, 6, kWidth});
  const auto out = probe->forward(context);
  ASSERT_EQ(out.sizes(), (std::vector<int64_t>{4, 2, kProbedObjectDims}));
  auto later_changed = context.clone();
  later_changed.select(1, 4).add_(1.0);
  EXPECT_TRUE(torch::equal(probe->forward(later_changed), out));
  auto observation_changed = context.clone();
  observation_changed.select(1, 1).add_(1.0);
  EXPECT_FALSE(torch::allclose(probe->forward(observation_changed), out));
}

TEST(ObjectProbe, PositionErrorIsInMetresOfTheRecordedPositions) {
  ObservationEncoder encoder(kWidth, true, false, small_keypoint_cnn());
  ObservationTensors o = scenes_of_a_moving_object(6);
  encoder->fit_normalization(o);
  ObjectProbe probe(kWidth, encoder->observation_tokens(), 2);
  // A probe that always says "at the training mean", whatever it sees.
  torch::NoGradGuard no_grad;
  probe->out->weight.zero_();
  probe->out->bias.zero_();
  const auto mean = encoder->object_mean.narrow(0, 0, 3);
  const auto expected = (o.objects.narrow(2, 0, 3) - mean).norm(2, 2).mean().item<double>();
  EXPECT_NEAR(object_probe_position_error(*encoder, *probe, o), expected, 1e-6);
  EXPECT_GT(expected, 0.05);
}

TEST(ObjectProbe, TeachesAnEncoderWhereAnObjectIsInTheFrame) {
  torch::manual_seed(2);
  ObservationEncoder encoder(kWidth, true, false, small_keypoint_cnn());
  const ObservationTensors o = scenes_of_a_moving_object(48);
  encoder->fit_normalization(o);
  ObjectSupervision supervision(1.0, *encoder, kWidth, 2);
  const auto encoder_parameters = encoder->parameters();
  const auto parameters = supervision.with_probe_parameters(encoder_parameters);
  // The model's own come first, in their order, so an optimiser's state lines up with them.
  ASSERT_GT(parameters.size(), encoder_parameters.size());
  for (std::size_t i = 0; i < encoder_parameters.size(); ++i) EXPECT_TRUE(parameters[i].is_same(encoder_parameters[i]));
  torch::optim::Adam optimizer(parameters, torch::optim::AdamOptions(3e-3));
  std::vector<NamedValue> before;
  supervision.append_metrics(before, *encoder, &o);
  for (int step = 0; step < 300; ++step) {
    optimizer.zero_grad();
    supervision.loss(*encoder, encoder->forward(o), o).backward();
    optimizer.step();
  }
  std::vector<NamedValue> after;
  supervision.append_metrics(after, *encoder, &o);
  ASSERT_EQ(after.size(), 2u);
  EXPECT_EQ(after[0].name, "object_probe_mse");
  EXPECT_EQ(after[1].name, "heldout_object_position_error");
  // An untrained head is off by about 16 cm; trained, it reads the square's place off
  // the keypoints to within millimetres.
  EXPECT_LT(after[1].value, 0.1 * before[1].value) << before[1].value << " m before, " << after[1].value << " m after";
}

TEST(ObjectSupervision, AtWeightZeroBuildsNothingDrawsNothingAndAddsNothing) {
  ObservationEncoder encoder(kWidth, true, false, small_keypoint_cnn());
  const ObservationTensors o = scenes_of_a_moving_object(4);
  torch::manual_seed(5);
  ObjectSupervision off(0.0, *encoder, kWidth, 2);
  const auto drawn_after = torch::randn({3});
  torch::manual_seed(5);
  EXPECT_TRUE(torch::equal(drawn_after, torch::randn({3})));
  EXPECT_FALSE(off.enabled());
  const auto model_parameters = encoder->parameters();
  const auto trained = off.with_probe_parameters(model_parameters);
  ASSERT_EQ(trained.size(), model_parameters.size());
  for (std::size_t i = 0; i < trained.size(); ++i) EXPECT_TRUE(trained[i].is_same(model_parameters[i]));
  EXPECT_EQ(off.loss(*encoder, encoder->forward(o), o).item<double>(), 0.0);
  std::vector<NamedValue> metrics;
  off.append_metrics(metrics, *encoder, &o);
  EXPECT_TRUE(metrics.empty());
}

TEST(ObjectSupervision, DemosWithoutObjectsAreRefusedNamingTheKey) {
  ObservationEncoder encoder(kWidth, true, false, small_keypoint_cnn());
  GAMBENCH_EXPECT_CONFIG_ERROR(ObjectSupervision(1.0, *encoder, kWidth, 0), "loss.object_probe",
                               "loss.object_probe regresses the objects' states the demos record, and these "
                               "demos record no objects; leave loss.object_probe at 0");
}

}  // namespace
}  // namespace gambench::policy_core
