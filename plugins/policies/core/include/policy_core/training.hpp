// What the policy plugins share around their models: the config keys every policy
// has, the learning-rate schedule, the effective config read back from a checkpoint,
// and turning a predicted chunk into the actions to execute.
#pragma once

#include <chrono>
#include <gambench/config.hpp>
#include <gambench/progress.hpp>
#include <gambench/types.hpp>
#include <torch/torch.h>

#include "policy_core/checkpoint.hpp"
#include "policy_core/episode_observations.hpp"
#include "policy_core/image_encoder.hpp"
#include "policy_core/samples.hpp"

namespace gambench::policy_core {

// A policy's default optimiser schedule: train.steps of train.batch_size samples, the
// linear warm-up's steps, and the decay per step of the weights' moving average.
struct TrainingSchedule {
  int64_t steps = 20000;
  int64_t batch_size = 64;
  int64_t warmup = 200;
  double ema_decay = 0.999;
};

// horizon, execute_steps, observation, model.width, model.heads, model.trunk_layers,
// train.{steps, batch_size, warmup, cosine_floor, weight_decay, speed_jitter,
// ema_decay, threads, seed}, the encoder's keys and loss.object_probe, with the paper's
// defaults scaled to a CPU and `schedule`'s.
void add_common_keys(ConfigSchema& schema, const TrainingSchedule& schedule);

// Rules across keys (execute_steps <= horizon); throws ConfigError naming the key.
void check_common_keys(const Config& config);

// observation=rgb with encoder.wrist_camera: the policy also reads Observation::wrist_rgb.
bool reads_wrist_camera(const Config& config);

// encoder.image_pooling, image_norm, keypoints, image_channels, wrist_camera and
// frame_history as the CNN's options.
ImageEncoderOptions image_encoder_options(const Config& config);

// Frames of another size than the training frames would be encoded without complaint
// by the pooling layers, and mean nothing to the weights: refused naming the policy,
// the camera and both sizes.
void check_frame_sizes(const std::string& policy, const Observation& observation, int64_t image_size, bool wrist);

// What act() reads for the config's observation mode, cameras and frame history.
EpisodeObservations episode_observations(const Config& config);

// The start of every policy's train(): the rules across keys checked, torch's thread
// count and global seed set from the config. Returns train.seed.
std::uint64_t begin_training(const Config& config);

// The training samples of the config's horizon, speed jitter and observation mode,
// jittered by a generator seeded with `seed`. In rgb mode a demo without frames is a
// ConfigError on "observation".
SampleSet training_samples(const Dataset& data, const Config& config, bool start_at_observed_pose, std::uint64_t seed);
// The same samples without speed jitter or recovery copies: what a held-out demo shows.
SampleSet held_out_samples(const Dataset& data, const Config& config, bool start_at_observed_pose);

// The control rate every demo of `data` was recorded at. A chunk's waypoints are one
// control period apart, so demos at different rates are refused, naming both rates.
double demonstration_rate(const Dataset& data);
// The rate a checkpoint's demos were recorded at: its "control_hz" metric.
double checkpoint_rate(const std::vector<NamedValue>& metrics, const std::string& directory);
// Refuses an episode whose task runs at another rate than the demos: the chunks would
// be replayed faster or slower than they were learnt. Names the policy, task and rates.
void check_episode_rate(const std::string& policy, double trained_hz, const EpisodeInfo& episode);

// Linear warm-up to 1, then cosine decay to `floor` (fractions of the peak rate).
double learning_rate_factor(int64_t step, int64_t steps, int64_t warmup, double floor);
// Sets every parameter group's rate: group i gets peaks[i] * factor.
void set_learning_rates(torch::optim::AdamW& optimizer, const std::vector<double>& peaks, double factor);

// The effective config a checkpoint was trained with, typed by `schema`. A missing or
// mistyped key means the checkpoint comes from another build or policy: refused with
// the directory and the key named.
Config manifest_config(const ConfigSchema& schema, const CheckpointManifest& manifest, const std::string& directory);
CheckpointManifest make_manifest(const std::string& variant, const std::string& data_key, const Config& config,
                                 const std::vector<NamedValue>& metrics);

// The first `count` waypoints of a (T, 7) chunk as actions.
ActionChunk to_actions(const torch::Tensor& chunk, int64_t count);

// An exponential moving average of a model's parameters, updated after every
// optimiser step; the weights a checkpoint keeps are the average's. Flow policies are
// known to be sensitive to where the last steps leave the weights; the average is
// that noise smoothed out. The decay ramps up as (1 + step) / (10 + step) so that
// early weights, far from the final ones, do not linger. Decay 0 keeps the last step's.
class ParameterAverage {
 public:
  ParameterAverage(std::vector<torch::Tensor> parameters, double decay);
  // The parameters of every group the optimiser steps.
  ParameterAverage(const torch::optim::Optimizer& optimizer, double decay);
  void update(int64_t step);
  // Writes the average into the parameters (once training ends).
  void copy_to_parameters();

 private:
  std::vector<torch::Tensor> parameters_, averages_;
  double decay_;
};

// Samples/s and step reports of a training loop.
class TrainingMeter {
 public:
  TrainingMeter(Progress& progress, std::string stage, int64_t steps, int64_t batch)
      : progress_(progress), stage_(std::move(stage)), steps_(steps), batch_(batch) {}
  void step(int64_t step, std::vector<NamedValue> metrics);
  double seconds() const;

 private:
  Progress& progress_;
  std::string stage_;
  int64_t steps_, batch_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// Wall time per named stage of a training loop, reported with the metrics so that every
// checkpoint says where its training time went. CPU tensor ops are synchronous, so a
// stage's time is its ops' time.
class StageClock {
 public:
  void start(const char* stage);  // ends the running stage first
  void stop();
  // "seconds_<stage>" for every stage, in the order first started.
  std::vector<NamedValue> seconds_by_stage() const;

 private:
  std::vector<std::pair<const char*, double>> totals_;
  std::size_t running_ = 0;  // index + 1 into totals_; 0 when none runs
  std::chrono::steady_clock::time_point since_;
};

}  // namespace gambench::policy_core
