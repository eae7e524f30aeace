#include "policy_core/training.hpp"

#include <malloc.h>

#include <cmath>
#include <limits>
#include <gambench/fingerprint.hpp>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace gambench::policy_core {

// libtorch's CPU allocator caches nothing, and glibc serves blocks above 32 MB (a batch's
// im2col buffers in rgb mode) with mmap and returns them at free, so every step faulted
// its buffers in again: a quarter of the time went to the kernel and rgb training ran at
// about half speed. Served from the heap and kept there, they are reused. It changes
// where tensors live, never their values.
static void keep_freed_memory_for_reuse() {
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
}

std::uint64_t begin_training(const Config& config) {
  check_common_keys(config);
  keep_freed_memory_for_reuse();
  torch::set_num_threads(static_cast<int>(config.integer("train.threads")));
  const auto seed = static_cast<std::uint64_t>(config.integer("train.seed"));
  torch::manual_seed(seed);
  return seed;
}

namespace {

SampleSet samples_of(const Dataset& data, const Config& config, bool start_at_observed_pose, bool augmented,
                     std::uint64_t seed) {
  const bool rgb = config.string("observation") == "rgb";
  const bool wrist = reads_wrist_camera(config);
  if (wrist) {
    for (const Demo& demo : data.demos) {
      for (const Observation& o : demo.observations) {
        if (o.wrist_rgb.empty()) {
          throw ConfigError("encoder.wrist_camera",
                            "encoder.wrist_camera needs the gripper camera's frame in every demo (eye_in_hand_rgb; "
                            "collect with wrist_camera=true); a " + demo.task + " demo has none");
        }
      }
    }
  }
  std::mt19937_64 rng(seed);
  try {
    return build_samples(data,
                         {.horizon = static_cast<int>(config.integer("horizon")),
                          .jitter_delta = augmented ? config.real("train.speed_jitter") : 0.0,
                          .with_images = rgb,
                          .with_wrist_images = wrist,
                          .start_at_observed_pose = start_at_observed_pose,
                          .perturbed_copies = augmented ? static_cast<int>(config.integer("train.perturbed_copies")) : 0,
                          .perturb_position = config.real("train.perturb_position"),
                          .perturb_yaw = config.real("train.perturb_yaw"),
                          // The previous act() call of a policy was execute_steps control steps ago.
                          .previous_frame_offset = rgb && config.integer("encoder.frame_history") == 2
                                                       ? static_cast<int>(config.integer("execute_steps"))
                                                       : 0},
                         rng);
  } catch (const std::invalid_argument& e) {
    if (rgb) throw ConfigError("observation", std::string("rgb observations need frames in every demo: ") + e.what());
    throw;
  }
}

}  // namespace

SampleSet training_samples(const Dataset& data, const Config& config, bool start_at_observed_pose, std::uint64_t seed) {
  return samples_of(data, config, start_at_observed_pose, true, seed);
}

SampleSet held_out_samples(const Dataset& data, const Config& config, bool start_at_observed_pose) {
  return samples_of(data, config, start_at_observed_pose, false, 0);
}

void add_common_keys(ConfigSchema& schema, const TrainingSchedule& schedule) {
  schema.integer("horizon", 30, 2.0, 200.0, "waypoints per predicted chunk (T)");
  schema.integer("execute_steps", 5, 1.0, 200.0, "actions executed from each chunk before replanning");
  schema.choice("observation", "state", {"state", "rgb"},
                "what the policy observes: object poses, or the rendered frame (plus proprio and instruction)");
  schema.integer("model.width", 64, 16.0, 4096.0, "token width of the encoder and trunk");
  schema.integer("model.heads", 4, 1.0, 64.0, "attention heads");
  schema.integer("model.trunk_layers", 2, 1.0, 32.0, "transformer layers over the observation tokens");
  schema.integer("train.steps", schedule.steps, 1.0, 10000000.0, "optimiser steps");
  schema.integer("train.batch_size", schedule.batch_size, 1.0, 65536.0, "samples per step");
  schema.integer("train.warmup", schedule.warmup, 0.0, 1000000.0, "linear warm-up steps");
  schema.real("train.cosine_floor", 0.05, 0.0, 1.0, "final learning rate as a fraction of the peak");
  schema.real("train.weight_decay", 0.1, 0.0, 10.0, "AdamW weight decay");
  schema.real("train.speed_jitter", 0.0, 0.0, 3.0, "speed jitter delta: alpha = e^U[-delta, delta] (0: none)");
  schema.integer("train.perturbed_copies", 0, 0.0, 16.0,
                 "recovery samples per open-gripper demo step: the observed end-effector pose moved and the "
                 "chunk blended back onto the demo's path over its first waypoints");
  schema.real("train.perturb_position", 0.02, 0.0, 0.2, "largest move per axis of a recovery sample's pose (m)");
  schema.real("train.perturb_yaw", 0.6, 0.0, 3.2, "largest turn about the vertical of a recovery sample's pose (rad)");
  schema.integer("train.image_shift", 0, 0.0, 16.0,
                 "largest random shift in pixels of each training frame, per axis, border repeated (rgb only; 0: "
                 "none)");
  schema.choice("encoder.image_pooling", "grid", {"grid", "keypoints"},
                "how the CNN's feature maps become image tokens: a 4x4 grid of averaged features, or spatial-softmax "
                "keypoints, the expected image position of each learnt feature map (rgb only)");
  schema.choice("encoder.image_norm", "none", {"none", "group"},
                "normalisation after each convolution of the CNN: none, or GroupNorm of 8 groups (rgb only)");
  schema.boolean("encoder.wrist_camera", false,
                 "also encode the frame of the camera on the gripper, through a CNN of its own (rgb only; the demos "
                 "need eye_in_hand_rgb, and evaluation renders it)");
  schema.integer("encoder.keypoints", 32, 1.0, 256.0,
                 "image tokens with encoder.image_pooling=keypoints: one per learnt feature map (rgb only)");
  schema.integer("encoder.image_channels", ImageEncoderOptions{}.channels, 8.0, 256.0,
                 "channels of the CNN's first convolution; the later ones have twice as many, the grid's last four "
                 "times (rgb only; a multiple of 8 with encoder.image_norm=group)");
  schema.integer("encoder.frame_history", 1, 1.0, 2.0,
                 "frames per camera the encoder sees: the current one, or also the one of the policy's previous call, "
                 "execute_steps control steps earlier (the first frame at an episode's start) (rgb only)");
  schema.real("loss.object_probe", 0.0, 0.0, 1000.0,
              "weight of an auxiliary loss in training only: a small head regresses each object's position and yaw "
              "from the proprio and image tokens, against the object states the demos record (privileged "
              "simulator labels; the policy never sees them at inference) (rgb only; 0: none)");
  schema.real("train.ema_decay", schedule.ema_decay, 0.0, 0.99999,
              "decay of the exponential moving average of the weights the checkpoint keeps (0: the last step's)");
  schema.integer("train.threads", 2, 1.0, 256.0, "CPU threads for libtorch (training and inference)");
  schema.integer("train.seed", 0, 0.0, {}, "initialisation, batch, noise and jitter seed");
}

void check_common_keys(const Config& config) {
  if (config.integer("execute_steps") > config.integer("horizon")) {
    throw ConfigError("execute_steps", "execute_steps (" + std::to_string(config.integer("execute_steps")) +
                                           ") must not exceed horizon (" + std::to_string(config.integer("horizon")) +
                                           ")");
  }
  if (config.integer("model.width") % config.integer("model.heads") != 0) {
    throw ConfigError("model.heads", "model.width (" + std::to_string(config.integer("model.width")) +
                                         ") must be a multiple of model.heads (" +
                                         std::to_string(config.integer("model.heads")) + ")");
  }
  if (config.string("observation") != "rgb") {
    // Keys that only change how frames are seen are refused without frames, rather
    // than silently ignored.
    auto refuse = [&](const std::string& key, const std::string& value) {
      throw ConfigError(key, key + " (" + value + ") concerns frames, and observation=" + config.string("observation") +
                                 " has none; set observation=rgb or leave " + key + " at its default");
    };
    if (config.integer("train.image_shift") > 0) refuse("train.image_shift", std::to_string(config.integer("train.image_shift")));
    if (config.string("encoder.image_pooling") != "grid") refuse("encoder.image_pooling", config.string("encoder.image_pooling"));
    if (config.string("encoder.image_norm") != "none") refuse("encoder.image_norm", config.string("encoder.image_norm"));
    if (config.boolean("encoder.wrist_camera")) refuse("encoder.wrist_camera", "true");
    if (config.integer("encoder.image_channels") != ImageEncoderOptions{}.channels) {
      refuse("encoder.image_channels", std::to_string(config.integer("encoder.image_channels")));
    }
    if (config.integer("encoder.frame_history") != 1) {
      refuse("encoder.frame_history", std::to_string(config.integer("encoder.frame_history")));
    }
    if (config.real("loss.object_probe") != 0.0) {
      std::ostringstream weight;
      weight << config.real("loss.object_probe");
      refuse("loss.object_probe", weight.str());
    }
  } else if (config.string("encoder.image_norm") == "group" &&
             config.integer("encoder.image_channels") % kImageNormGroups != 0) {
    const std::string groups = std::to_string(kImageNormGroups);
    throw ConfigError("encoder.image_channels",
                      "encoder.image_channels (" + std::to_string(config.integer("encoder.image_channels")) +
                          ") must be a multiple of " + groups + " with encoder.image_norm=group (" + groups + " groups)");
  }
}

bool reads_wrist_camera(const Config& config) {
  return config.string("observation") == "rgb" && config.boolean("encoder.wrist_camera");
}

ImageEncoderOptions image_encoder_options(const Config& config) {
  return {.pooling = config.string("encoder.image_pooling") == "keypoints" ? ImagePooling::keypoints : ImagePooling::grid,
          .group_norm = config.string("encoder.image_norm") == "group",
          .keypoints = config.integer("encoder.keypoints"),
          .channels = config.integer("encoder.image_channels"),
          .wrist_camera = config.boolean("encoder.wrist_camera"),
          .frame_history = config.integer("encoder.frame_history")};
}

void check_frame_sizes(const std::string& policy, const Observation& observation, int64_t image_size, bool wrist) {
  auto check = [&](const Image& image, const char* camera) {
    if (image.width == image_size && image.height == image_size) return;
    throw std::invalid_argument(policy + " was trained on " + std::to_string(image_size) + "x" +
                                std::to_string(image_size) + " " + camera + " frames, the observation has " +
                                std::to_string(image.width) + "x" + std::to_string(image.height));
  };
  check(observation.rgb, "scene camera");
  if (wrist) check(observation.wrist_rgb, "wrist camera");
}

EpisodeObservations episode_observations(const Config& config) {
  const bool rgb = config.string("observation") == "rgb";
  return {rgb, reads_wrist_camera(config), rgb && config.integer("encoder.frame_history") == 2};
}

double learning_rate_factor(int64_t step, int64_t steps, int64_t warmup, double floor) {
  if (step <= warmup) return static_cast<double>(step) / static_cast<double>(std::max<int64_t>(warmup, 1));
  const double progress = static_cast<double>(step - warmup) / static_cast<double>(std::max<int64_t>(steps - warmup, 1));
  return floor + 0.5 * (1.0 - floor) * (1.0 + std::cos(M_PI * std::min(progress, 1.0)));
}

void set_learning_rates(torch::optim::AdamW& optimizer, const std::vector<double>& peaks, double factor) {
  auto& groups = optimizer.param_groups();
  for (std::size_t i = 0; i < groups.size(); ++i) {
    static_cast<torch::optim::AdamWOptions&>(groups[i].options()).lr(peaks.at(i) * factor);
  }
}

namespace {
std::string hertz(double rate) {
  std::ostringstream text;
  text << rate << " Hz";
  return text.str();
}
}  // namespace

double demonstration_rate(const Dataset& data) {
  if (data.demos.empty()) throw std::invalid_argument("no demonstrations to train on");
  const Demo& first = data.demos.front();
  for (std::size_t i = 1; i < data.demos.size(); ++i) {
    const Demo& demo = data.demos[i];
    if (std::abs(demo.control_hz - first.control_hz) > 1e-9) {
      throw std::invalid_argument("demonstrations at different control rates: demo 0 (" + first.task + ") at " +
                                  hertz(first.control_hz) + ", demo " + std::to_string(i) + " (" + demo.task + ") at " +
                                  hertz(demo.control_hz));
    }
  }
  return first.control_hz;
}

double checkpoint_rate(const std::vector<NamedValue>& metrics, const std::string& directory) {
  for (const auto& metric : metrics) {
    if (metric.name == "control_hz" && metric.value > 0) return metric.value;
  }
  throw std::runtime_error(directory + ": checkpoint has no control_hz metric; it was written by another build");
}

void check_episode_rate(const std::string& policy, double trained_hz, const EpisodeInfo& episode) {
  if (std::abs(episode.control_hz - trained_hz) <= 1e-9) return;
  throw std::invalid_argument(policy + " was trained on demonstrations at " + hertz(trained_hz) + ", task '" +
                              episode.task + "' runs at " + hertz(episode.control_hz) +
                              " (set the task's control_hz, or retrain)");
}

Config manifest_config(const ConfigSchema& schema, const CheckpointManifest& manifest, const std::string& directory) {
  Config config;
  for (const ConfigKeySpec& key : schema.keys()) {
    const std::string* text = nullptr;
    for (const auto& [name, value] : manifest.config) {
      if (name == key.name) text = &value;
    }
    const std::string where = directory + ": checkpoint config key '" + key.name + "'";
    if (text == nullptr) throw std::runtime_error(where + " is missing; it was written by another policy or build");
    const auto json = nlohmann::json::parse(*text);
    try {
      switch (key.kind) {
        case ValueKind::boolean: config.set(key.name, json.get<bool>(), "checkpoint"); break;
        case ValueKind::integer: config.set(key.name, json.get<std::int64_t>(), "checkpoint"); break;
        case ValueKind::real: config.set(key.name, json.get<double>(), "checkpoint"); break;
        case ValueKind::string: config.set(key.name, json.get<std::string>(), "checkpoint"); break;
        case ValueKind::integer_list: config.set(key.name, json.get<std::vector<std::int64_t>>(), "checkpoint"); break;
        case ValueKind::real_list: config.set(key.name, json.get<std::vector<double>>(), "checkpoint"); break;
        case ValueKind::string_list: config.set(key.name, json.get<std::vector<std::string>>(), "checkpoint"); break;
      }
    } catch (const nlohmann::json::exception&) {
      throw std::runtime_error(where + " has value " + *text + " of the wrong type");
    }
  }
  return config;
}

CheckpointManifest make_manifest(const std::string& variant, const std::string& data_key, const Config& config,
                                 const std::vector<NamedValue>& metrics) {
  CheckpointManifest manifest{variant, GAMBENCH_BUILD_FINGERPRINT, data_key, {}, {}};
  for (const auto& entry : config.entries()) manifest.config.emplace_back(entry.name, config_value_text(entry.value));
  for (const auto& metric : metrics) manifest.metrics.emplace_back(metric.name, metric.value);
  return manifest;
}

ActionChunk to_actions(const torch::Tensor& chunk, int64_t count) {
  const auto values = chunk.to(torch::kFloat64).contiguous();
  auto a = values.accessor<double, 2>();
  ActionChunk out;
  for (int64_t t = 0; t < std::min(count, values.size(0)); ++t) {
    out.push_back({{a[t][0], a[t][1], a[t][2]}, {a[t][3], a[t][4], a[t][5]}, a[t][6]});
  }
  return out;
}

ParameterAverage::ParameterAverage(std::vector<torch::Tensor> parameters, double decay)
    : parameters_(std::move(parameters)), decay_(decay) {
  torch::NoGradGuard no_grad;
  // No copies when off: every loop below then runs over an empty list.
  if (decay_ > 0) {
    for (const auto& parameter : parameters_) averages_.push_back(parameter.detach().clone());
  }
}

namespace {
std::vector<torch::Tensor> stepped_parameters(const torch::optim::Optimizer& optimizer) {
  std::vector<torch::Tensor> parameters;
  for (const auto& group : optimizer.param_groups()) {
    parameters.insert(parameters.end(), group.params().begin(), group.params().end());
  }
  return parameters;
}
}  // namespace

ParameterAverage::ParameterAverage(const torch::optim::Optimizer& optimizer, double decay)
    : ParameterAverage(stepped_parameters(optimizer), decay) {}

void ParameterAverage::update(int64_t step) {
  torch::NoGradGuard no_grad;
  const double decay = std::min(decay_, (1.0 + static_cast<double>(step)) / (10.0 + static_cast<double>(step)));
  for (std::size_t i = 0; i < averages_.size(); ++i) {
    averages_[i].mul_(decay).add_(parameters_[i].detach(), 1.0 - decay);
  }
}

void ParameterAverage::copy_to_parameters() {
  torch::NoGradGuard no_grad;
  for (std::size_t i = 0; i < averages_.size(); ++i) parameters_[i].copy_(averages_[i]);
}

void TrainingMeter::step(int64_t step, std::vector<NamedValue> metrics) {
  if (step % 25 != 0 && step != steps_) return;
  progress_.report({stage_, step, steps_, static_cast<double>(step * batch_) / std::max(seconds(), 1e-9),
                    std::move(metrics)});
}

double TrainingMeter::seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void StageClock::start(const char* stage) {
  stop();
  std::size_t index = 0;
  while (index < totals_.size() && std::string_view(totals_[index].first) != stage) ++index;
  if (index == totals_.size()) totals_.emplace_back(stage, 0.0);
  running_ = index + 1;
  since_ = std::chrono::steady_clock::now();
}

void StageClock::stop() {
  if (running_ == 0) return;
  totals_[running_ - 1].second += std::chrono::duration<double>(std::chrono::steady_clock::now() - since_).count();
  running_ = 0;
}

std::vector<NamedValue> StageClock::seconds_by_stage() const {
  std::vector<NamedValue> out;
  for (const auto& [stage, seconds] : totals_) out.push_back({std::string("seconds_") + stage, seconds});
  return out;
}

}  // namespace gambench::policy_core
