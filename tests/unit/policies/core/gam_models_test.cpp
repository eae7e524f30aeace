// GAM's learned parts on small fixed data: each loss falls under training, the
// tokenizer overfits a handful of shapes, masks and tokens behave as specified.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "../../../support/silent_progress.hpp"
#include "policy_core/alp.hpp"
#include "policy_core/executor.hpp"
#include "policy_core/observation_encoder.hpp"
#include "policy_core/planner.hpp"
#include "policy_core/rotation.hpp"
#include "policy_core/saf.hpp"
#include "policy_core/samples.hpp"
#include "policy_core/tokenizer.hpp"
#include "../../../support/expect_throws_message.hpp"

namespace gambench::policy_core {
namespace {

using ::testing::HasSubstr;


// Eight smooth, distinct chunks of 10 continuous waypoints.
torch::Tensor fixed_shapes() {
  torch::manual_seed(3);
  const auto t = torch::linspace(0, 1, 10).view({1, 10, 1});
  const auto direction = torch::randn({8, 1, 10});
  return torch::sin(3 * t * direction) + 0.5 * direction;
}

ObservationTensors fixed_observations(int64_t n) {
  torch::manual_seed(4);
  ObservationTensors o;
  o.proprio = torch::randn({n, kProprioDims});
  o.objects = torch::randn({n, 2, kObjectDims});
  o.instruction = torch::randint(1, kInstructionVocabulary, {n, kInstructionTokens}, torch::kLong);
  return o;
}

TEST(Tokenizer, OverfitsASmallSetOfShapesBelowAStatedError) {
  RvqVae model(TokenizerOptions{.horizon = 10, .waypoint_dims = 10, .levels = 3, .codebook_size = 16,
                                .latent_dim = 32, .hidden = 64, .beta = 0.25, .steps = 600, .batch_size = 8,
                                .learning_rate = 2e-3, .restart_every = 50});
  test::SilentProgress progress;
  const auto shapes = fixed_shapes();
  const TokenizerMetrics before = evaluate_tokenizer(model, shapes);
  const TokenizerMetrics after = train_tokenizer(model, shapes, 0, progress);
  EXPECT_LT(after.reconstruction_mae, 0.05) << "before training: " << before.reconstruction_mae;
  ASSERT_EQ(after.perplexity.size(), 3u);
  EXPECT_GT(after.perplexity[0], 1.5);  // more than one code in use
  EXPECT_DOUBLE_EQ(after.compression_ratio, 10.0 * 7.0 / 3.0);
  const auto codes = model->codes(shapes);
  EXPECT_EQ(codes.sizes(), (std::vector<int64_t>{8, 3}));
  EXPECT_TRUE(torch::allclose(model->decode_codes(codes), model->forward(shapes).reconstruction.detach(), 1e-5, 1e-5));
}

TEST(Planner, TrainingStepsLowerTheTokenAndHeadLossesOnAFixedBatch) {
  torch::manual_seed(0);
  Planner planner(PlannerOptions{32, 4, 1, 3, 16, false});
  const auto observations = fixed_observations(16);
  planner->encoder->fit_normalization(observations);
  const auto codes = torch::randint(16, {16, 3}, torch::kLong);
  const auto z_pose = torch::randn({16, 10});
  torch::optim::Adam optimizer(planner->parameters(), torch::optim::AdamOptions(3e-3));
  auto losses = [&] {
    const PlannerOutput out = planner->forward(observations, codes);
    return std::pair{torch::nn::functional::cross_entropy(out.logits.reshape({-1, 16}), codes.reshape({-1})),
                     torch::mse_loss(out.z_pose, z_pose)};
  };
  const auto [ce0, reg0] = losses();
  for (int step = 0; step < 60; ++step) {
    const auto [ce, reg] = losses();
    optimizer.zero_grad();
    (ce + reg).backward();
    optimizer.step();
  }
  const auto [ce1, reg1] = losses();
  EXPECT_LT(ce1.item<double>(), 0.5 * ce0.item<double>());
  EXPECT_LT(reg1.item<double>(), 0.5 * reg0.item<double>());
  // Greedy decoding returns codes of the right shape and an h_intent of the model width.
  const PlannerOutput planned = planner->plan(observations.rows(torch::arange(2)));
  EXPECT_EQ(planned.logits.sizes(), (std::vector<int64_t>{2, 3, 16}));
  EXPECT_EQ(planned.h_intent.sizes(), (std::vector<int64_t>{2, 32}));
}

TEST(Planner, ASchemaPositionDoesNotSeeLaterCodes) {
  torch::manual_seed(1);
  Planner planner(PlannerOptions{32, 4, 2, 3, 16, false});
  planner->eval();
  const auto observations = fixed_observations(1);
  auto a = torch::tensor({{1, 2, 3}}, torch::kLong), b = torch::tensor({{1, 2, 9}}, torch::kLong);
  torch::NoGradGuard no_grad;
  const auto la = planner->forward(observations, a).logits, lb = planner->forward(observations, b).logits;
  // Levels 1 and 2 are predicted before code 3 is known; h_intent sees it.
  EXPECT_TRUE(torch::allclose(la.narrow(1, 0, 3), lb.narrow(1, 0, 3)));
  EXPECT_FALSE(torch::allclose(planner->forward(observations, a).h_intent, planner->forward(observations, b).h_intent));
}

TEST(Executor, FlowMatchingStepsLowerTheLossAndWithAlpStayFinite) {
  torch::manual_seed(2);
  Executor executor(ExecutorOptions{10, 32, 4, 2, 8, 10});
  const auto x1 = fixed_shapes();
  const auto condition = torch::randn({8, 8});
  torch::optim::Adam optimizer(executor->parameters(), torch::optim::AdamOptions(3e-3));
  auto generator = at::detail::createCPUGenerator(5);
  const auto t = torch::rand({8}, generator, torch::kFloat32);
  const auto x0 = torch::randn(x1.sizes(), generator, torch::kFloat32);
  const auto tt = t.view({8, 1, 1});
  const auto x_t = (1 - tt) * x0 + tt * x1;
  auto loss_of = [&] {
    const auto v = executor->forward(x_t, t, condition);
    const auto estimate = x_t + (1 - tt) * v;
    return torch::mse_loss(v, alp_target(x1, estimate) - x0) + velocity_loss(estimate, x1);
  };
  const double first = loss_of().item<double>();
  for (int step = 0; step < 80; ++step) {
    const auto loss = loss_of();
    optimizer.zero_grad();
    loss.backward();
    for (const auto& p : executor->parameters()) {
      if (p.grad().defined()) {
        ASSERT_TRUE(torch::isfinite(p.grad()).all().item<bool>());
      }
    }
    optimizer.step();
  }
  EXPECT_LT(loss_of().item<double>(), 0.5 * first);
  const auto sampled = executor->sample(torch::randn({2, 10, 10}), condition.narrow(0, 0, 2), 10);
  EXPECT_TRUE(torch::isfinite(sampled).all().item<bool>());
}

TEST(Alp, Float32ChunksWithAHeldTailGiveFiniteTargetsAndGradients) {
  // The end of a demo holds its last waypoint: epsilon-long steps that a float32
  // cumulative sum cannot resolve.
  auto truth = torch::zeros({1, 30, 7});
  truth.index_put_({0, torch::indexing::Slice(0, 10), 0}, torch::linspace(0, 1, 10));
  truth.index_put_({0, torch::indexing::Slice(10), 0}, 1.0);
  const auto predicted = (truth + 0.01 * torch::randn({1, 30, 7})).requires_grad_(true);
  const auto target = alp_target(truth, predicted);
  EXPECT_EQ(target.scalar_type(), torch::kFloat32);
  EXPECT_TRUE(torch::isfinite(target).all().item<bool>());
  target.sum().backward();
  EXPECT_TRUE(torch::isfinite(predicted.grad()).all().item<bool>());
}

TEST(ContinuousWaypoints, RoundTripKeepsPositionsGripperAndRotations) {
  torch::manual_seed(6);
  auto chunks = torch::randn({4, 5, 7}, torch::kFloat64);
  chunks.index_put_({torch::indexing::Ellipsis, torch::indexing::Slice(3, 6)},
                    chunks.index({torch::indexing::Ellipsis, torch::indexing::Slice(3, 6)}).clamp(-1.5, 1.5));
  const auto continuous = to_continuous_waypoints(chunks);
  EXPECT_EQ(continuous.size(2), kContinuousWaypointDims);
  EXPECT_TRUE(torch::allclose(from_continuous_waypoints(continuous), chunks, 1e-9, 1e-9));
}

TEST(Masks, PrefixAttendsToItselfAndLaterPositionsAreCausal) {
  const auto mask = prefix_causal_mask(2, 4);
  const float blocked = -std::numeric_limits<float>::infinity();
  EXPECT_EQ(mask[0][1].item<float>(), 0.0f);
  EXPECT_EQ(mask[1][2].item<float>(), blocked);
  EXPECT_EQ(mask[2][1].item<float>(), 0.0f);
  EXPECT_EQ(mask[2][3].item<float>(), blocked);
  EXPECT_EQ(mask[3][2].item<float>(), 0.0f);
}

// A three-step demo whose end effector sits at x = 0.1 * step and whose object sits at
// (0.3, 0.2, 0.05); action i moves the end effector to the next step.
Dataset three_step_demo() {
  Demo demo;
  demo.task = "put_spoon";
  for (int i = 0; i < 3; ++i) {
    Observation o;
    o.proprio.end_effector = {{0.1 * i, 0.0, 0.2}, {0.0, 0.5, 0.0}};
    o.proprio.gripper = 1.0 - i;
    o.objects = {{"spoon", {{0.3, 0.2, 0.05}, {0.0, 0.0, 0.0}}}};
    o.instruction = "put the spoon on the towel";
    demo.observations.push_back(o);
    demo.actions.push_back({{0.1 * (i + 1), 0.0, 0.2}, {0.0, 0.5, 0.0}, -1.0});
  }
  return {"key", {demo}};
}

TEST(Samples, ChunksCanStartAtTheObservedPose) {
  std::mt19937_64 rng(1);
  const SampleSet plain = build_samples(three_step_demo(), {.horizon = 4}, rng);
  const SampleSet anchored = build_samples(three_step_demo(), {.horizon = 4, .start_at_observed_pose = true}, rng);
  ASSERT_EQ(plain.chunks.sizes(), (std::vector<int64_t>{3, 4, 7}));
  ASSERT_EQ(anchored.chunks.sizes(), (std::vector<int64_t>{3, 5, 7}));
  // Waypoint 0 is the observation's pose and gripper opening; the rest are the same chunk.
  EXPECT_FLOAT_EQ(anchored.chunks[1][0][0].item<float>(), 0.1f);
  EXPECT_FLOAT_EQ(anchored.chunks[1][0][4].item<float>(), 0.5f);
  EXPECT_FLOAT_EQ(anchored.chunks[1][0][6].item<float>(), 0.0f);
  EXPECT_TRUE(torch::equal(anchored.chunks.narrow(1, 1, 4), plain.chunks));
  // The chunk holds the last action past the demo's end.
  EXPECT_FLOAT_EQ(plain.chunks[2][3][0].item<float>(), 0.3f);
}

TEST(Samples, ObjectFeaturesIncludeTheOffsetFromTheEndEffector) {
  std::mt19937_64 rng(1);
  const SampleSet samples = build_samples(three_step_demo(), {.horizon = 2}, rng);
  ASSERT_EQ(samples.observations.objects.sizes(), (std::vector<int64_t>{3, 1, kObjectDims}));
  const auto object = samples.observations.objects[2][0];  // end effector at (0.2, 0, 0.2)
  EXPECT_NEAR(object[0].item<float>(), 0.3f, 1e-6);
  EXPECT_NEAR(object[3].item<float>(), 1.0f, 1e-6);  // cos of yaw 0
  EXPECT_NEAR(object[5].item<float>(), 0.1f, 1e-6);
  EXPECT_NEAR(object[6].item<float>(), 0.2f, 1e-6);
  EXPECT_NEAR(object[7].item<float>(), -0.15f, 1e-6);
}

TEST(Samples, RecoveryCopiesMoveTheObservedPoseAndBlendBackOntoTheDemo) {
  std::mt19937_64 plain_rng(3), rng(3);
  const SampleOptions plain_options{.horizon = 7, .start_at_observed_pose = true};
  SampleOptions options = plain_options;
  options.perturbed_copies = 2;
  options.perturb_position = 0.03;
  options.perturb_yaw = 0.5;
  const SampleSet plain = build_samples(three_step_demo(), plain_options, plain_rng);
  const SampleSet samples = build_samples(three_step_demo(), options, rng);
  // Only step 0 has the gripper open (1, 0, -1): two copies of it, after it.
  ASSERT_EQ(samples.chunks.size(0), 3 + 2);
  EXPECT_TRUE(torch::equal(samples.chunks[0], plain.chunks[0]));
  EXPECT_TRUE(torch::equal(samples.chunks[3], plain.chunks[1]));
  for (int copy = 1; copy <= 2; ++copy) {
    const auto chunk = samples.chunks[copy];
    const auto moved = samples.observations.proprio[copy], original = plain.observations.proprio[0];
    const auto shift = (moved.narrow(0, 0, 3) - original.narrow(0, 0, 3)).abs();
    EXPECT_GT(shift.max().item<float>(), 0.0f);
    EXPECT_LE(shift.max().item<float>(), 0.03f + 1e-6f);
    // Waypoint 0 is the moved pose; from kPerturbationBlendSteps on, the demo's own.
    EXPECT_TRUE(torch::allclose(chunk[0].narrow(0, 0, 3), moved.narrow(0, 0, 3), 1e-6, 1e-6));
    EXPECT_TRUE(torch::allclose(chunk.narrow(0, kPerturbationBlendSteps, 7 + 1 - kPerturbationBlendSteps),
                                plain.chunks[0].narrow(0, kPerturbationBlendSteps, 7 + 1 - kPerturbationBlendSteps),
                                1e-5, 1e-6));
    // In between, part of the move is left: waypoint 1 keeps 1 - 1/blend of it.
    const auto left = chunk[1].narrow(0, 0, 3) - plain.chunks[0][1].narrow(0, 0, 3);
    const auto full = moved.narrow(0, 0, 3) - original.narrow(0, 0, 3);
    EXPECT_TRUE(torch::allclose(left, full * (1.0 - 1.0 / kPerturbationBlendSteps), 1e-5, 1e-6));
    // The turn is about the vertical only: both stored rotation columns keep their
    // heights (proprio 5 and 8).
    EXPECT_NEAR(moved[5].item<float>(), original[5].item<float>(), 1e-5);
    EXPECT_NEAR(moved[8].item<float>(), original[8].item<float>(), 1e-5);
  }
  options.perturb_yaw = -0.1;
  GAMBENCH_EXPECT_THROWS_MESSAGE(build_samples(three_step_demo(), options, rng), std::invalid_argument,
                                 HasSubstr("must not be negative"));
}

// A scene of an end effector and one object, yawed by `theta` about the vertical
// through `pivot`.
Observation yawed_scene(double theta, const std::array<double, 2>& pivot) {
  const auto turn = [&](double x, double y, double z) {
    return std::array<double, 3>{pivot[0] + std::cos(theta) * x - std::sin(theta) * y,
                                 pivot[1] + std::sin(theta) * x + std::cos(theta) * y, z};
  };
  // The gripper points down, as in the tasks: its x axis is vertical and its heading is
  // its y axis, at yaw 0.4 + pi/2 + theta.
  const double half_pi = std::acos(0.0);
  const auto down = rotvec_to_matrix(torch::tensor({0.0, half_pi, 0.0}, torch::kFloat64));
  const auto yaw = rotvec_to_matrix(torch::tensor({0.0, 0.0, 0.4 + theta}, torch::kFloat64));
  const auto rotvec = matrix_to_rotvec(torch::matmul(yaw, down));
  Observation o;
  o.proprio.end_effector = {turn(0.1, -0.05, 0.2),
                            {rotvec[0].item<double>(), rotvec[1].item<double>(), rotvec[2].item<double>()}};
  o.objects = {{"spoon", {turn(0.25, 0.1, 0.05), {0.0, 0.0, 1.2 + theta}}}};
  o.instruction = "put the spoon on the towel";
  return o;
}

TEST(Samples, HeadingFrameObjectFeaturesAreInvariantToYawingTheScene) {
  const Observation base = yawed_scene(0.0, {0.0, 0.0});
  const auto reference = observation_tensors({&base}, false).objects[0][0];
  ASSERT_EQ(reference.size(0), 13);
  for (double theta : {0.7, -2.0, 3.0}) {
    const Observation turned = yawed_scene(theta, {0.3, -0.2});
    const auto features = observation_tensors({&turned}, false).objects[0][0];
    EXPECT_TRUE(torch::allclose(features.narrow(0, 8, 5), reference.narrow(0, 8, 5), 1e-5, 1e-5)) << theta;
    // The world-frame features do change.
    EXPECT_FALSE(torch::allclose(features.narrow(0, 5, 2), reference.narrow(0, 5, 2), 1e-3, 1e-3)) << theta;
  }
  // Offset (0.15, 0.15, -0.15) seen from a gripper heading h = 0.4 + pi/2; relative
  // yaw 1.2 - h.
  const double h = 0.4 + std::acos(0.0);
  EXPECT_NEAR(reference[8].item<float>(), std::cos(h) * 0.15 + std::sin(h) * 0.15, 1e-5);
  EXPECT_NEAR(reference[9].item<float>(), std::cos(h) * 0.15 - std::sin(h) * 0.15, 1e-5);
  EXPECT_NEAR(reference[10].item<float>(), -0.15f, 1e-6);
  EXPECT_NEAR(reference[11].item<float>(), std::cos(1.2 - h), 1e-5);
  EXPECT_NEAR(reference[12].item<float>(), std::sin(1.2 - h), 1e-5);
}

// Frames whose first channel names the pixel: 12 * row + column.
ObservationTensors observations_with_numbered_pixels(int64_t n) {
  ObservationTensors o = fixed_observations(n);
  const auto numbers = (12 * torch::arange(10).view({10, 1}) + torch::arange(12).view({1, 12})).to(torch::kUInt8);
  o.images = torch::zeros({n, 10, 12, 3}, torch::kUInt8);
  o.images.select(3, 0).copy_(numbers.expand({n, 10, 12}));
  return o;
}

TEST(Samples, ShiftedFramesMoveWithinTheLimitRepeatTheBorderAndLeaveTheRest) {
  const ObservationTensors o = observations_with_numbered_pixels(16);
  auto generator = at::detail::createCPUGenerator(5);
  const ObservationTensors shifted = with_shifted_frames(o, 2, generator);
  ASSERT_EQ(shifted.images.sizes(), o.images.sizes());
  EXPECT_TRUE(torch::equal(shifted.proprio, o.proprio));
  EXPECT_TRUE(torch::equal(shifted.objects, o.objects));
  EXPECT_TRUE(torch::equal(shifted.instruction, o.instruction));
  int moved = 0;
  for (int64_t i = 0; i < 16; ++i) {
    const auto frame = shifted.images[i].select(2, 0).to(torch::kLong);
    // The centre pixel shows which source pixel the frame starts from.
    const int64_t centre = frame[5][5].item<int64_t>(), dy = centre / 12 - 5, dx = centre % 12 - 5;
    ASSERT_LE(std::abs(dy), 2) << "frame " << i;
    ASSERT_LE(std::abs(dx), 2) << "frame " << i;
    moved += dy != 0 || dx != 0;
    for (int64_t y = 0; y < 10; ++y) {
      for (int64_t x = 0; x < 12; ++x) {
        const int64_t expected = 12 * std::clamp<int64_t>(y + dy, 0, 9) + std::clamp<int64_t>(x + dx, 0, 11);
        ASSERT_EQ(frame[y][x].item<int64_t>(), expected) << "frame " << i << " pixel " << y << "," << x;
      }
    }
    EXPECT_TRUE(torch::equal(shifted.images[i].narrow(2, 1, 2), o.images[i].narrow(2, 1, 2)));
  }
  EXPECT_GT(moved, 8);
  auto again = at::detail::createCPUGenerator(5);
  EXPECT_TRUE(torch::equal(with_shifted_frames(o, 2, again).images, shifted.images));
}

TEST(Samples, APreviousFrameMovesWithItsCurrentFrameAndTheDrawsStayTheSame) {
  ObservationTensors o = observations_with_numbered_pixels(16);
  const ObservationTensors one_frame = o;
  o.previous_images = o.images.clone();
  o.wrist_images = o.images.flip({1});
  o.previous_wrist_images = o.wrist_images.clone();
  auto generator = at::detail::createCPUGenerator(5), alone = at::detail::createCPUGenerator(5);
  const ObservationTensors shifted = with_shifted_frames(o, 2, generator);
  EXPECT_TRUE(torch::equal(shifted.previous_images, shifted.images));
  EXPECT_TRUE(torch::equal(shifted.previous_wrist_images, shifted.wrist_images));
  // The scene camera's offsets are those drawn without previous frames, the wrist
  // camera's come after them.
  EXPECT_TRUE(torch::equal(shifted.images, with_shifted_frames(one_frame, 2, alone).images));
  EXPECT_FALSE(torch::equal(shifted.wrist_images, o.wrist_images));
}

// A demo of `steps` steps whose frames are filled with their step number.
Dataset numbered_frames_demo(int steps) {
  Demo demo;
  demo.task = "put_spoon";
  for (int i = 0; i < steps; ++i) {
    Observation o;
    o.proprio.end_effector = {{0.01 * i, 0.0, 0.2}, {0.0, 0.5, 0.0}};
    o.objects = {{"spoon", {{0.3, 0.2, 0.05}, {0.0, 0.0, 0.0}}}};
    o.instruction = "put the spoon on the towel";
    o.rgb = {4, 4, std::vector<std::uint8_t>(4 * 4 * 3, static_cast<std::uint8_t>(i))};
    o.wrist_rgb = {4, 4, std::vector<std::uint8_t>(4 * 4 * 3, static_cast<std::uint8_t>(100 + i))};
    demo.observations.push_back(o);
    demo.actions.push_back({{0.01 * (i + 1), 0.0, 0.2}, {0.0, 0.5, 0.0}, 1.0});
  }
  return {"key", {demo}};
}

TEST(Samples, PreviousFramesAreThoseOfTheStepOneReplanningEarlierAndOfStepZeroBeforeIt) {
  std::mt19937_64 rng(1);
  const SampleSet samples = build_samples(
      numbered_frames_demo(7), {.horizon = 2, .with_images = true, .with_wrist_images = true, .previous_frame_offset = 3},
      rng);
  ASSERT_TRUE(samples.observations.previous_images.defined());
  ASSERT_EQ(samples.observations.previous_images.sizes(), samples.observations.images.sizes());
  for (int t = 0; t < 7; ++t) {
    const int earlier = std::max(t - 3, 0);
    EXPECT_EQ(samples.observations.images[t].flatten()[0].item<int>(), t);
    EXPECT_EQ(samples.observations.previous_images[t].flatten()[0].item<int>(), earlier) << "step " << t;
    EXPECT_EQ(samples.observations.previous_wrist_images[t].flatten()[0].item<int>(), 100 + earlier) << "step " << t;
  }
  const auto rows = samples.observations.rows(torch::tensor({5, 1}, torch::kLong));
  EXPECT_EQ(rows.previous_images[0].flatten()[0].item<int>(), 2);
  EXPECT_EQ(rows.previous_images[1].flatten()[0].item<int>(), 0);
  const SampleSet one_frame = build_samples(numbered_frames_demo(7), {.horizon = 2, .with_images = true}, rng);
  EXPECT_FALSE(one_frame.observations.previous_images.defined());
  EXPECT_FALSE(one_frame.observations.previous_wrist_images.defined());
}

TEST(Samples, ZeroShiftKeepsTheFramesAndDrawsNothing) {
  const ObservationTensors o = observations_with_numbered_pixels(4);
  auto used = at::detail::createCPUGenerator(9), fresh = at::detail::createCPUGenerator(9);
  EXPECT_TRUE(with_shifted_frames(o, 0, used).images.is_same(o.images));
  EXPECT_TRUE(torch::equal(torch::randint(1000, {8}, used, torch::kLong), torch::randint(1000, {8}, fresh, torch::kLong)));
}

TEST(ObservationEncoder, ALoadedLayoutOfOtherFeatureSizesIsRefusedWithBothSizes) {
  ObservationEncoder encoder(16, false);
  EXPECT_NO_THROW(encoder->check_loaded_layout("ck"));
  // What loading a checkpoint with 6-D object features does to the buffers and weights.
  torch::NoGradGuard no_grad;
  encoder->object->weight.set_(torch::zeros({16, 6}));
  GAMBENCH_EXPECT_THROWS_MESSAGE(
      encoder->check_loaded_layout("old_ck"), std::runtime_error,
      ::testing::AllOf(HasSubstr("old_ck"), HasSubstr("object features are 6-D, this build's are " +
                                                      std::to_string(kObjectDims) + "-D")));
}

TEST(InstructionTokens, AreDeterministicCaseBlindAndPadded) {
  const auto a = instruction_tokens("Put the spoon on the towel");
  EXPECT_EQ(a, instruction_tokens("put THE spoon, on the towel."));
  ASSERT_EQ(static_cast<int64_t>(a.size()), kInstructionTokens);
  EXPECT_EQ(a[1], a[4]);  // "the" twice
  EXPECT_NE(a[0], 0);
  EXPECT_EQ(a[6], 0);     // padding after six words
  EXPECT_NE(a, instruction_tokens("put the carrot on the plate"));
}

}  // namespace
}  // namespace gambench::policy_core
