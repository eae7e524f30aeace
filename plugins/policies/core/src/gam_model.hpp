// The trained GAM model behind GamPolicy: its networks, normalisers and the options
// it was built with. Private to policy_core (the policy and its training share it).
#pragma once

#include "policy_core/anchor.hpp"
#include "policy_core/chunk_frame.hpp"
#include "policy_core/episode_observations.hpp"
#include "policy_core/executor.hpp"
#include "policy_core/planner.hpp"
#include "policy_core/saf.hpp"
#include "policy_core/samples.hpp"
#include "policy_core/tokenizer.hpp"
#include "policy_core/training.hpp"

namespace gambench::policy_core {

struct GamModel {
  Config config;
  std::string data_key;
  std::vector<NamedValue> metrics;
  RvqVae tokenizer{nullptr};
  Planner planner{nullptr};
  Executor executor{nullptr};
  Normalizer shape, z_pose, z_time;
  int64_t image_size = 0;
  double control_hz = 0;  // of the demonstrations
  at::Generator noise = at::detail::createCPUGenerator(0);
  std::vector<float> h_intent;
  EpisodeObservations observed;

  bool saf;
  FrameOptions frame;
  // SAF decodes its canonical waypoint 0 onto the observed pose, so anchored SAF chunks
  // keep it; without SAF the pose anchor turns chunks into the pose's frame instead.
  bool keeps_observed_pose() const { return saf && frame.anchored(); }
  bool relative_to_pose() const { return !saf && frame.anchor == ChunkAnchor::pose; }

  SafOptions saf_options() const {
    SafOptions options;
    if (saf) options.axes = saf_axes_named(config.string("saf.axes"));
    return options;
  }

  // Waypoints per chunk: the horizon, after the observed pose where SAF keeps it.
  int64_t chunk_length() const { return config.integer("horizon") + (keeps_observed_pose() ? 1 : 0); }

  // z_pose drawn by the executor's flow as one more row after the shape's waypoints
  // (z_pose and a continuous waypoint are both 10-D), jointly with the shape, instead
  // of regressed by the Modulation head: a regressed frame averages the frames of
  // different modes (speeds, lift heights, grasp sides) that the flow keeps apart.
  bool zpose_in_flow() const { return saf && config.string("saf.zpose") == "flow"; }
  int64_t executor_rows() const { return chunk_length() + (zpose_in_flow() ? 1 : 0); }

  GamModel(const Config& c, bool rgb, bool use_saf)
      : config(c), observed(episode_observations(c)), saf(use_saf), frame(frame_options(c)) {
    const int64_t width = c.integer("model.width");
    tokenizer = RvqVae(TokenizerOptions{.horizon = chunk_length(),
                                        .waypoint_dims = kContinuousWaypointDims,
                                        .levels = c.integer("tokenizer.levels"),
                                        .codebook_size = c.integer("tokenizer.codebook_size"),
                                        .latent_dim = c.integer("tokenizer.latent_dim"),
                                        .hidden = c.integer("tokenizer.hidden"),
                                        .beta = c.real("tokenizer.beta"),
                                        .steps = c.integer("tokenizer.steps"),
                                        .batch_size = c.integer("tokenizer.batch_size"),
                                        .learning_rate = c.real("tokenizer.learning_rate")});
    planner = Planner(PlannerOptions{width, c.integer("model.heads"), c.integer("model.trunk_layers"),
                                     c.integer("tokenizer.levels"), c.integer("tokenizer.codebook_size"), rgb,
                                     frame.gripper_observations, image_encoder_options(c)});
    executor = Executor(ExecutorOptions{executor_rows(), width, c.integer("model.heads"),
                                        c.integer("model.executor_blocks"), width});
  }
};

}  // namespace gambench::policy_core
