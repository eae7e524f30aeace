// regression: the raw baseline of the paper's ablation. GAM's observation encoder and
// trunk, with one query token whose hidden state a linear head maps to the absolute,
// time-indexed chunk of the next `horizon` waypoints; trained with MSE. Rotations are
// regressed in the continuous 6-D form the GAM variants use: rotation vectors jump at
// angle pi, where the experts' top-down grasps sit, and a mean across the jump is a
// tilted pose. Chunks are in the frame frame.anchor names (the observed pose's, by
// default, as for the GAM variants). It executes the first `execute_steps` of each chunk.
#include <filesystem>
#include <optional>
#include <gambench/plugin.hpp>

#include "policy_core/chunk_frame.hpp"
#include "policy_core/held_out.hpp"
#include "policy_core/object_probe.hpp"
#include "policy_core/observation_encoder.hpp"
#include "policy_core/saf.hpp"
#include "policy_core/samples.hpp"
#include "policy_core/training.hpp"

namespace {

using namespace gambench;
using namespace gambench::policy_core;

struct ChunkRegressorImpl : torch::nn::Module {
  ChunkRegressorImpl(const Config& c, bool rgb) {
    const int64_t width = c.integer("model.width");
    encoder = register_module("encoder", ObservationEncoder(width, rgb, frame_options(c).gripper_observations, image_encoder_options(c)));
    trunk = register_module("trunk", Trunk(width, c.integer("model.heads"), c.integer("model.trunk_layers")));
    query = register_parameter("query", 0.02 * torch::randn({1, 1, width}));
    head = register_module("head", torch::nn::Linear(width, c.integer("horizon") * kContinuousWaypointDims));
  }
  // Normalised continuous chunks (B, T*10).
  torch::Tensor forward(const ObservationTensors& observations) { return chunks_from(encoder->forward(observations)); }
  // The same from the encoder's output, which the object probe reads too; the query's
  // hidden state is kept as the embedding.
  torch::Tensor chunks_from(const torch::Tensor& context) {
    const auto sequence = torch::cat({context, query.expand({context.size(0), 1, query.size(2)})}, 1);
    hidden = trunk->forward(sequence).select(1, sequence.size(1) - 1);
    return head->forward(hidden);
  }
  ObservationEncoder encoder{nullptr};
  Trunk trunk{nullptr};
  torch::Tensor query, hidden;
  torch::nn::Linear head{nullptr};
};
TORCH_MODULE(ChunkRegressor);

class RegressionPolicy final : public Policy {
 public:
  ConfigSchema config_schema() const override {
    ConfigSchema schema;
    add_common_keys(schema, TrainingSchedule{});
    add_frame_keys(schema, /*saf=*/false);
    schema.real("train.learning_rate", 1e-3, 0.0, 1.0, "peak AdamW learning rate");
    return schema;
  }

  TrainSummary train(const Dataset& data, const Config& config, Progress& progress) override {
    const std::uint64_t seed = begin_training(config);
    const bool rgb = config.string("observation") == "rgb";
    const FrameOptions frame = frame_options(config);
    const DemoSplit split = split_held_out(data);
    SampleSet samples = training_samples(split.train, config, frame.anchored(), seed);
    if (frame.anchored()) samples.chunks = chunks_relative_to_first_pose(samples.chunks);
    config_ = config;
    data_key_ = data.key;
    control_hz_ = demonstration_rate(split.train);
    image_size_ = rgb ? static_cast<int>(samples.observations.images.size(1)) : 0;
    model_ = ChunkRegressor(config, rgb);
    observed_ = episode_observations(config);
    model_->encoder->fit_normalization(samples.observations);
    const auto continuous = to_continuous_waypoints(samples.chunks.to(torch::kFloat64)).to(torch::kFloat32);
    chunks_ = Normalizer::fit(continuous, 2, kOutputStdFloor);
    const auto y = chunks_.apply(continuous).flatten(1);

    ObjectSupervision object_supervision(config.real("loss.object_probe"), *model_->encoder,
                                         config.integer("model.width"), samples.observations.objects.size(1));
    const double peak = config.real("train.learning_rate");
    torch::optim::AdamW optimizer(object_supervision.with_probe_parameters(model_->parameters()), torch::optim::AdamWOptions(peak).betas({0.9, 0.95}).weight_decay(
                                                            config.real("train.weight_decay")));
    const int64_t steps = config.integer("train.steps"), batch = config.integer("train.batch_size");
    const int64_t image_shift = config.integer("train.image_shift");
    auto generator = at::detail::createCPUGenerator(seed + 1);
    ParameterAverage average(optimizer, config.real("train.ema_decay"));
    TrainingMeter meter(progress, "regression", steps, batch);
    double mse = 0;
    model_->train();
    for (int64_t step = 1; step <= steps && !progress.stop_requested(); ++step) {
      set_learning_rates(optimizer, {peak},
                         learning_rate_factor(step, steps, config.integer("train.warmup"), config.real("train.cosine_floor")));
      const auto index = torch::randint(y.size(0), {batch}, generator, torch::kLong);
      const auto observations = with_shifted_frames(samples.observations.rows(index), image_shift, generator);
      const auto context = model_->encoder->forward(observations);
      const auto chunk_loss = torch::mse_loss(model_->chunks_from(context), y.index_select(0, index));
      const auto loss = chunk_loss + object_supervision.loss(*model_->encoder, context, observations);
      optimizer.zero_grad();
      loss.backward();
      optimizer.step();
      average.update(step);
      mse = chunk_loss.item<double>();
      meter.step(step, {{"mse", mse}});
    }
    average.copy_to_parameters();
    model_->eval();
    metrics_ = {{"final_mse", mse},
                {"samples", static_cast<double>(y.size(0))},
                {"train_seconds", meter.seconds()},
                {"image_size", static_cast<double>(image_size_)},
                {"control_hz", control_hz_},
                {"waypoint_dims", static_cast<double>(kContinuousWaypointDims)}};
    std::optional<SampleSet> held;
    if (object_supervision.enabled() && !split.held_out.demos.empty()) {
      held = held_out_samples(split.held_out, config, frame.anchored());
    }
    object_supervision.append_metrics(metrics_, *model_->encoder, held ? &held->observations : nullptr);
    append_held_out_metrics(metrics_, *this, split.held_out);
    return {metrics_};
  }

  void save(const std::string& directory) const override {
    if (!model_) throw std::runtime_error("regression: save() before train() or load()");
    const std::filesystem::path dir(directory);
    std::filesystem::create_directories(dir);
    torch::serialize::OutputArchive archive, weights;
    model_->save(weights);
    archive.write("model", weights);
    chunks_.write(archive, "chunks");
    archive.save_to((dir / "weights.pt").string());
    write_manifest(dir, make_manifest("regression", data_key_, config_, metrics_));
  }

  void load(const std::string& directory) override {
    const CheckpointManifest manifest = read_manifest(directory, "regression");
    config_ = manifest_config(config_schema(), manifest, directory);
    data_key_ = manifest.data_key;
    metrics_.clear();
    bool continuous = false;
    for (const auto& [name, value] : manifest.metrics) {
      metrics_.push_back({name, value});
      if (name == "image_size") image_size_ = static_cast<int>(value);
      if (name == "waypoint_dims") continuous = value == static_cast<double>(kContinuousWaypointDims);
    }
    if (!continuous) {
      throw std::runtime_error("regression: checkpoint " + directory +
                               " regresses rotation vectors (no waypoint_dims metric of 10); this build regresses the "
                               "6-D rotation form: retrain it");
    }
    control_hz_ = checkpoint_rate(metrics_, directory);
    model_ = ChunkRegressor(config_, config_.string("observation") == "rgb");
    observed_ = episode_observations(config_);
    torch::serialize::InputArchive archive, weights;
    archive.load_from((std::filesystem::path(directory) / "weights.pt").string());
    archive.read("model", weights);
    model_->load(weights);
    model_->encoder->check_loaded_layout(directory);
    chunks_.read(archive, "chunks");
    model_->eval();
    torch::set_num_threads(static_cast<int>(config_.integer("train.threads")));
  }

  void reset(const EpisodeInfo& episode) override {
    if (!model_) throw std::runtime_error("regression: reset() before train() or load()");
    check_episode_rate("regression", control_hz_, episode);
    observed_.reset();
  }

  ActionChunk act(const Observation& observation) override {
    if (!model_) throw std::runtime_error("regression: act() before train() or load()");
    torch::NoGradGuard no_grad;
    if (image_size_ > 0) check_frame_sizes("regression", observation, image_size_, observes_wrist_camera());
    const auto normalised = model_->forward(observed_.next(observation));
    const auto continuous = chunks_.invert(normalised.view({config_.integer("horizon"), kContinuousWaypointDims}));
    auto chunk = from_continuous_waypoints(continuous.to(torch::kFloat64).unsqueeze(0));
    if (frame_options(config_).anchored()) chunk = chunks_from_pose_frame(chunk, observed_pose(observation));
    chunk = chunk[0].to(torch::kFloat32);
    const auto hidden = model_->hidden.contiguous();
    embedding_.assign(hidden.data_ptr<float>(), hidden.data_ptr<float>() + hidden.numel());
    return to_actions(chunk, config_.integer("execute_steps"));
  }

  std::vector<float> embedding() const override { return embedding_; }
  int observed_image_size() const override { return image_size_; }
  bool observes_wrist_camera() const override { return model_ && reads_wrist_camera(config_); }

 private:
  Config config_;
  std::string data_key_;
  int image_size_ = 0;
  double control_hz_ = 0;  // of the demonstrations
  ChunkRegressor model_{nullptr};
  Normalizer chunks_;
  std::vector<NamedValue> metrics_;
  std::vector<float> embedding_;
  EpisodeObservations observed_;
};

}  // namespace

GAMBENCH_REGISTER_POLICY(RegressionPolicy, "regression",
                         "baseline: GAM's encoder and trunk, MSE regression of the time-indexed chunk (6-D rotations)")
