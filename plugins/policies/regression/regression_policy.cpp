// regression: the raw baseline of the paper's ablation. An MLP maps the state
// observation to the absolute, time-indexed chunk of the next `horizon` waypoints and
// is trained with MSE; it executes the first `execute_steps` of each chunk.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <gambench/plugin.hpp>
#include <random>

#include "policy_core/checkpoint.hpp"
#include "policy_core/samples.hpp"

namespace {

using namespace gambench;
using namespace gambench::policy_core;

struct MlpImpl : torch::nn::Module {
  MlpImpl(int64_t inputs, int64_t hidden, int64_t depth, int64_t outputs) {
    int64_t width = inputs;
    for (int64_t i = 0; i < depth; ++i) {
      layers.push_back(register_module("hidden" + std::to_string(i), torch::nn::Linear(width, hidden)));
      width = hidden;
    }
    head = register_module("head", torch::nn::Linear(width, outputs));
  }
  torch::Tensor forward(const torch::Tensor& x) {
    torch::Tensor h = x;
    for (auto& layer : layers) h = torch::relu(layer->forward(h));
    last_hidden = h;
    return head->forward(h);
  }
  std::vector<torch::nn::Linear> layers;
  torch::nn::Linear head{nullptr};
  torch::Tensor last_hidden;
};
TORCH_MODULE(Mlp);

class RegressionPolicy final : public Policy {
 public:
  ConfigSchema config_schema() const override {
    ConfigSchema schema;
    schema.integer("horizon", 30, 1.0, 200.0, "waypoints per predicted chunk");
    schema.integer("execute_steps", 5, 1.0, 200.0, "actions executed from each chunk before replanning");
    schema.choice("observation", "state", {"state", "rgb"}, "what the policy observes");
    schema.integer("model.hidden", 256, 8.0, 8192.0, "MLP width");
    schema.integer("model.depth", 3, 1.0, 16.0, "MLP hidden layers");
    schema.integer("train.steps", 3000, 1.0, 10000000.0, "optimiser steps");
    schema.integer("train.batch_size", 256, 1.0, 65536.0, "samples per step");
    schema.real("train.learning_rate", 1e-3, 0.0, 1.0, "peak AdamW learning rate");
    schema.real("train.weight_decay", 0.1, 0.0, 10.0, "AdamW weight decay");
    schema.integer("train.warmup", 100, 0.0, 1000000.0, "linear warm-up steps");
    schema.real("train.cosine_floor", 0.05, 0.0, 1.0, "final learning rate as a fraction of the peak");
    schema.real("train.speed_jitter", 0.0, 0.0, 3.0, "delta of the speed jitter (0: none)");
    schema.integer("train.threads", 2, 1.0, 256.0, "CPU threads for libtorch");
    schema.integer("train.seed", 0, 0.0, {}, "initialisation, batch and jitter seed");
    return schema;
  }

  TrainSummary train(const Dataset& data, const Config& config, Progress& progress) override {
    if (config.string("observation") != "state") {
      throw ConfigError("observation", "regression implements state observations only; rgb is not implemented yet");
    }
    if (config.integer("execute_steps") > config.integer("horizon")) {
      throw ConfigError("execute_steps", "execute_steps must not exceed horizon");
    }
    config_ = config;
    horizon_ = config.integer("horizon");
    execute_steps_ = config.integer("execute_steps");
    data_key_ = data.key;
    torch::set_num_threads(static_cast<int>(config.integer("train.threads")));
    const auto seed = static_cast<std::uint64_t>(config.integer("train.seed"));
    torch::manual_seed(seed);
    std::mt19937_64 rng(seed);
    const SampleSet samples = build_samples(data, static_cast<int>(horizon_), config.real("train.speed_jitter"), rng);
    inputs_ = Normalizer::fit(samples.features, 1);
    outputs_ = Normalizer::fit(samples.chunks, 2);
    const auto x = inputs_.apply(samples.features);
    const auto y = outputs_.apply(samples.chunks).flatten(1);
    build_model(samples.features.size(1));

    torch::optim::AdamW optimizer(model_->parameters(), torch::optim::AdamWOptions(config.real("train.learning_rate"))
                                                            .betas({0.9, 0.95})
                                                            .weight_decay(config.real("train.weight_decay")));
    const int64_t steps = config.integer("train.steps"), batch = config.integer("train.batch_size");
    const int64_t warmup = config.integer("train.warmup");
    const double peak = config.real("train.learning_rate"), floor = config.real("train.cosine_floor") * peak;
    auto generator = at::detail::createCPUGenerator(seed);
    double loss_value = 0;
    const auto start = std::chrono::steady_clock::now();
    model_->train();
    for (int64_t step = 1; step <= steps && !progress.stop_requested(); ++step) {
      const double lr = step <= warmup ? peak * static_cast<double>(step) / static_cast<double>(std::max<int64_t>(warmup, 1))
                                       : floor + 0.5 * (peak - floor) *
                                                     (1 + std::cos(M_PI * static_cast<double>(step - warmup) /
                                                                   static_cast<double>(std::max<int64_t>(steps - warmup, 1))));
      for (auto& group : optimizer.param_groups()) static_cast<torch::optim::AdamWOptions&>(group.options()).lr(lr);
      const auto index = torch::randint(x.size(0), {batch}, generator, torch::kLong);
      const auto loss = torch::mse_loss(model_->forward(x.index_select(0, index)), y.index_select(0, index));
      optimizer.zero_grad();
      loss.backward();
      optimizer.step();
      loss_value = loss.item<double>();
      if (step % 50 == 0 || step == steps) {
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        progress.report({"regression", step, steps, static_cast<double>(step * batch) / seconds,
                         {{"mse", loss_value}, {"lr", lr}}});
      }
    }
    model_->eval();
    metrics_ = {{"final_mse", loss_value}, {"samples", static_cast<double>(x.size(0))}};
    return {{{"final_mse", loss_value}, {"samples", static_cast<double>(x.size(0))}}};
  }

  void save(const std::string& directory) const override {
    if (!model_) throw std::runtime_error("regression: save() before train() or load()");
    const std::filesystem::path dir(directory);
    std::filesystem::create_directories(dir);
    torch::serialize::OutputArchive archive;
    model_->save(archive);
    archive.write("input_mean", inputs_.mean);
    archive.write("input_std", inputs_.std);
    archive.write("output_mean", outputs_.mean);
    archive.write("output_std", outputs_.std);
    archive.save_to((dir / "weights.pt").string());
    CheckpointManifest manifest{"regression", GAMBENCH_BUILD_FINGERPRINT, data_key_, {}, {}};
    for (const auto& entry : config_.entries()) manifest.config.emplace_back(entry.name, config_value_text(entry.value));
    for (const auto& [name, value] : metrics_) manifest.metrics.emplace_back(name, value);
    manifest.metrics.emplace_back("input_features", static_cast<double>(inputs_.mean.size(0)));
    write_manifest(dir, manifest);
  }

  void load(const std::string& directory) override {
    const CheckpointManifest manifest = read_manifest(directory, "regression");
    auto integer = [&](const std::string& key) {
      for (const auto& [name, text] : manifest.config) {
        if (name == key) return std::stoll(text);
      }
      throw std::runtime_error(directory + ": manifest config lacks '" + key + "'");
    };
    horizon_ = integer("horizon");
    execute_steps_ = integer("execute_steps");
    hidden_ = integer("model.hidden");
    depth_ = integer("model.depth");
    int64_t features = 0;
    for (const auto& [name, value] : manifest.metrics) {
      if (name == "input_features") features = static_cast<int64_t>(value);
    }
    if (features <= 0) throw std::runtime_error(directory + ": manifest lacks input_features");
    model_ = Mlp(features, hidden_, depth_, horizon_ * 7);
    torch::serialize::InputArchive archive;
    archive.load_from((std::filesystem::path(directory) / "weights.pt").string());
    model_->load(archive);
    archive.read("input_mean", inputs_.mean);
    archive.read("input_std", inputs_.std);
    archive.read("output_mean", outputs_.mean);
    archive.read("output_std", outputs_.std);
    model_->eval();
  }

  void reset(const EpisodeInfo&) override {}

  ActionChunk act(const Observation& observation) override {
    if (!model_) throw std::runtime_error("regression: act() before train() or load()");
    torch::NoGradGuard no_grad;
    const auto x = inputs_.apply(state_features(observation)).unsqueeze(0);
    const auto chunk = outputs_.invert(model_->forward(x).view({horizon_, 7})).to(torch::kFloat64).contiguous();
    embedding_ = std::vector<float>(model_->last_hidden.data_ptr<float>(),
                                    model_->last_hidden.data_ptr<float>() + model_->last_hidden.numel());
    auto a = chunk.accessor<double, 2>();
    ActionChunk out;
    for (int64_t t = 0; t < execute_steps_; ++t) {
      out.push_back({{a[t][0], a[t][1], a[t][2]}, {a[t][3], a[t][4], a[t][5]}, a[t][6]});
    }
    return out;
  }

  std::vector<float> embedding() const override { return embedding_; }

 private:
  void build_model(int64_t features) {
    hidden_ = config_.integer("model.hidden");
    depth_ = config_.integer("model.depth");
    model_ = Mlp(features, hidden_, depth_, horizon_ * 7);
  }

  Config config_;
  int64_t horizon_ = 30, execute_steps_ = 5, hidden_ = 256, depth_ = 3;
  std::string data_key_;
  Normalizer inputs_, outputs_;
  Mlp model_{nullptr};
  std::vector<std::pair<std::string, double>> metrics_;
  std::vector<float> embedding_;
};

}  // namespace

GAMBENCH_REGISTER_POLICY(RegressionPolicy, "regression",
                         "baseline: MLP regression of the absolute time-indexed chunk (MSE), state observations")
