#include "policy_core/gam_policy.hpp"

#include <filesystem>
#include <optional>

#include "policy_core/alp.hpp"
#include "policy_core/anchor.hpp"
#include "policy_core/chunk_frame.hpp"
#include "policy_core/executor.hpp"
#include "policy_core/held_out.hpp"
#include "policy_core/object_probe.hpp"
#include "policy_core/planner.hpp"
#include "policy_core/saf.hpp"
#include "policy_core/samples.hpp"
#include "policy_core/tokenizer.hpp"
#include "policy_core/training.hpp"

namespace gambench::policy_core {

struct GamPolicy::Model {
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

  Model(const Config& c, bool rgb, bool use_saf)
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

namespace {

// Shapes the tokenizer and executor see: SAF canonical shapes, or the raw chunks, in
// the continuous 10-D waypoint form (rotation vectors of canonical rotations reach
// angle pi, where they jump).
struct Shapes {
  torch::Tensor shapes;  // (N, T, 10)
  torch::Tensor z_pose;  // (N, 10), undefined without SAF
};

Shapes shapes_of(const torch::Tensor& chunks, bool use_saf, const SafOptions& options) {
  if (!use_saf) return {to_continuous_waypoints(chunks.to(torch::kFloat64)).to(torch::kFloat32), {}};
  const SafResult result = saf(chunks.to(torch::kFloat64), options);
  return {to_continuous_waypoints(result.canonical).to(torch::kFloat32),
          frame_to_zpose(result.frame).to(torch::kFloat32)};
}

}  // namespace

GamPolicy::GamPolicy(GamVariant variant) : variant_(std::move(variant)) {}
GamPolicy::~GamPolicy() = default;

ConfigSchema GamPolicy::config_schema() const {
  ConfigSchema schema;
  // The paper's batch of 256: the same 1.28 M samples as 20,000 steps of 64, rates by
  // the square-root rule (2x for 4x the batch), warm-up and weight average kept equal in
  // samples; paired against 64 x 20,000 in results/batch_recipe.
  add_common_keys(schema, TrainingSchedule{.steps = 5000, .batch_size = 256, .warmup = 50, .ema_decay = 0.996});
  schema.integer("model.executor_blocks", 3, 1.0, 32.0, "DiT blocks of the executor");
  schema.integer("tokenizer.codebook_size", 1024, 2.0, 65536.0, "codebook size K of every RVQ level");
  schema.integer("tokenizer.levels", 3, 1.0, 8.0, "residual quantisation levels (schema tokens per chunk)");
  schema.integer("tokenizer.latent_dim", 256, 2.0, 4096.0, "RVQ latent dimension");
  schema.integer("tokenizer.hidden", 256, 8.0, 8192.0, "RVQ-VAE encoder and decoder width");
  schema.real("tokenizer.beta", 1.0, 0.0, 1000.0, "commitment weight beta");
  schema.integer("tokenizer.steps", 1500, 1.0, 10000000.0, "tokenizer (stage 1) optimiser steps");
  schema.integer("tokenizer.batch_size", 256, 1.0, 65536.0, "tokenizer samples per step");
  schema.real("tokenizer.learning_rate", 1e-3, 0.0, 1.0, "tokenizer Adam learning rate");
  schema.boolean("loss.plan", true, "L_plan: the planner's token cross-entropy (the z_pose/z_time heads always train)");
  schema.boolean("loss.vel", true, "L_vel: the velocity-profile loss");
  schema.real("loss.lambda_vel", 2.0, 0.0, 1000.0, "weight lambda of L_vel");
  schema.real("loss.lambda_cls", 1.0, 0.0, 1000.0, "weight of the token cross-entropy");
  schema.real("loss.lambda_reg", 1.0, 0.0, 1000.0, "weight of the z_pose and z_time regression");
  schema.real("train.trunk_learning_rate", 2e-3, 0.0, 1.0, "peak AdamW rate of the encoder, trunk and heads");
  schema.real("train.executor_learning_rate", 2e-3, 0.0, 1.0, "peak AdamW rate of the executor");
  schema.integer("inference.flow_steps", 10, 1.0, 1000.0, "Euler steps of the flow at inference");
  schema.real("inference.noise_scale", 1.0, 0.0, 4.0,
              "standard deviation of the flow's starting noise at inference (1: samples the trained distribution; "
              "below 1 trades the samples' spread for staying near the flow's typical output)");
  schema.real("train.planned_code_rate", 0.5, 0.0, 1.0,
              "fraction of samples whose schema prefix is the planner's own greedy codes instead of the "
              "tokenizer's (scheduled sampling: at inference the executor is conditioned on planned codes)");
  add_frame_keys(schema, variant_.saf);
  if (variant_.saf) {
    schema.choice("saf.zpose", "head", {"head", "flow"},
                  "where decoding takes z_pose from: the Modulation head's regression (the paper's), or flow: the "
                  "executor draws it jointly with the shape, as one more row of its output (the head still trains)");
    schema.choice("saf.axes", "heading", {"principal", "motion", "upright", "heading"},
                  "SAF basis U: principal axes of the positions (the paper's); motion: u1 along the chunk's "
                  "displacement and u2 its first orientation's approach axis; upright: u3 the table normal and u1 "
                  "the principal axis of the horizontal spread (invariant to rotations about the vertical only; "
                  "decoding keeps U upright); heading: upright with u1 the first orientation's horizontal heading");
  }
  return schema;
}

TrainSummary GamPolicy::train(const Dataset& data, const Config& config, Progress& progress) {
  frame_options(config);  // refuses a frame the observations cannot support, before any work
  const std::uint64_t seed = begin_training(config);
  const bool rgb = config.string("observation") == "rgb";
  const auto horizon = config.integer("horizon");
  // Building the model draws torch's randomness; the samples draw none of it.
  auto model = std::make_unique<Model>(config, rgb, variant_.saf);
  const DemoSplit split = split_held_out(data);
  SampleSet samples = training_samples(split.train, config, model->frame.anchored(), seed);
  if (model->relative_to_pose()) samples.chunks = chunks_relative_to_first_pose(samples.chunks);
  model->data_key = data.key;
  model->control_hz = demonstration_rate(split.train);
  if (rgb) model->image_size = samples.observations.images.size(1);
  model->planner->encoder->fit_normalization(samples.observations);

  const Shapes shapes = shapes_of(samples.chunks, variant_.saf, model->saf_options());
  model->shape = Normalizer::fit(shapes.shapes, 1, kOutputStdFloor);
  const auto x1_all = model->shape.apply(shapes.shapes);
  torch::Tensor z_pose_all;
  if (variant_.saf) {
    model->z_pose = Normalizer::fit(shapes.z_pose, 1, kOutputStdFloor);
    z_pose_all = model->z_pose.apply(shapes.z_pose);
  }
  const auto arc = cumulative_arc_length(samples.chunks.to(torch::kFloat64)).select(1, -1).unsqueeze(1).to(torch::kFloat32);
  model->z_time = Normalizer::fit(arc, 1, kOutputStdFloor);
  const auto z_time_all = model->z_time.apply(arc);

  // Stage 1: the tokenizer, whose codes label every sample.
  StageClock clock;
  clock.start("tokenizer");
  const TokenizerMetrics tokens = train_tokenizer(model->tokenizer, x1_all, seed, progress);
  const auto codes_all = model->tokenizer->codes(x1_all);
  const int64_t shape_rows = model->chunk_length();
  // What the executor's flow generates: the shape, then z_pose where it is drawn there.
  const auto flow_all = model->zpose_in_flow() ? torch::cat({x1_all, z_pose_all.unsqueeze(1)}, 1) : x1_all;

  // Stage 2: planner and executor, jointly; the object probe learns with the planner.
  ObservationEncoderImpl& encoder = *model->planner->encoder;
  ObjectSupervision object_supervision(config.real("loss.object_probe"), encoder, config.integer("model.width"),
                                       samples.observations.objects.size(1));
  torch::optim::AdamW optimizer({torch::optim::OptimizerParamGroup(
                                     object_supervision.with_probe_parameters(model->planner->parameters())),
                                 torch::optim::OptimizerParamGroup(model->executor->parameters())},
                                torch::optim::AdamWOptions(config.real("train.trunk_learning_rate"))
                                    .betas({0.9, 0.95})
                                    .weight_decay(config.real("train.weight_decay")));
  const std::vector<double> peaks{config.real("train.trunk_learning_rate"), config.real("train.executor_learning_rate")};
  const int64_t steps = config.integer("train.steps"), batch = config.integer("train.batch_size");
  const int64_t k = config.integer("tokenizer.codebook_size");
  const double planned_code_rate = config.real("train.planned_code_rate");
  const int64_t image_shift = config.integer("train.image_shift");
  const bool plan_loss = config.boolean("loss.plan"), vel_loss = config.boolean("loss.vel");
  const double lambda_vel = config.real("loss.lambda_vel"), lambda_cls = config.real("loss.lambda_cls"),
               lambda_reg = config.real("loss.lambda_reg");
  auto generator = at::detail::createCPUGenerator(seed + 1);
  ParameterAverage average(optimizer, config.real("train.ema_decay"));
  TrainingMeter meter(progress, "policy", steps, batch);
  double cls_value = 0, reg_value = 0, flow_value = 0, vel_value = 0;
  model->planner->train();
  model->executor->train();
  for (int64_t step = 1; step <= steps && !progress.stop_requested(); ++step) {
    clock.start("batch");
    set_learning_rates(optimizer, peaks,
                       learning_rate_factor(step, steps, config.integer("train.warmup"), config.real("train.cosine_floor")));
    const auto index = torch::randint(samples.observations.size(), {batch}, generator, torch::kLong);
    const auto codes = codes_all.index_select(0, index);
    const auto x1 = flow_all.index_select(0, index);
    const ObservationTensors observations =
        with_shifted_frames(samples.observations.rows(index), image_shift, generator);
    // One encoding serves both planner passes: the CNN is most of an rgb step.
    clock.start("planner");
    const auto context = encoder.forward(observations);
    auto given_codes = codes;
    if (planned_code_rate > 0) {
      // Only the sampled rows need the planner's own codes (rows are independent: no
      // batch statistics, no dropout), so the no-grad pass runs on those alone.
      const auto rows = torch::rand({batch}, generator, torch::kFloat32).lt(planned_code_rate).nonzero().squeeze(1);
      if (rows.numel() > 0) {
        clock.start("planner_no_grad");
        torch::NoGradGuard no_grad;
        const auto planned =
            model->planner->forward_from_context(context.detach().index_select(0, rows), codes.index_select(0, rows))
                .logits.argmax(2);
        given_codes = codes.index_copy(0, rows, planned);
      }
    }
    // The cross-entropy always targets the tokenizer's codes; the prefix it is
    // conditioned on, and h_intent, come from the mixed codes.
    clock.start("planner");
    const PlannerOutput plan = model->planner->forward_from_context(context, given_codes);
    auto loss = torch::zeros({});
    if (plan_loss) {
      const auto cls = torch::nn::functional::cross_entropy(plan.logits.reshape({-1, k}), codes.reshape({-1}));
      loss = loss + lambda_cls * cls;
      cls_value = cls.item<double>();
    }
    auto reg = torch::mse_loss(plan.z_time, z_time_all.index_select(0, index));
    if (variant_.saf) reg = reg + torch::mse_loss(plan.z_pose, z_pose_all.index_select(0, index));
    loss = loss + lambda_reg * reg + object_supervision.loss(encoder, context, observations);

    clock.start("executor");
    const auto t = torch::rand({batch}, generator, torch::kFloat32);
    const auto x0 = torch::randn(x1.sizes(), generator, torch::kFloat32);
    const auto tt = t.view({batch, 1, 1});
    const auto x_t = (1 - tt) * x0 + tt * x1;
    const auto velocity = model->executor->forward(x_t, t, plan.h_intent);
    const auto estimate = x_t + (1 - tt) * velocity;  // the executor's current x1
    clock.start("alp_and_losses");
    // ALP and L_vel concern the waypoints only, not a z_pose row.
    const auto shape_x1 = x1.narrow(1, 0, shape_rows), shape_estimate = estimate.narrow(1, 0, shape_rows);
    auto target = variant_.alp ? alp_target(shape_x1, shape_estimate) : shape_x1;
    if (model->zpose_in_flow()) target = torch::cat({target, x1.narrow(1, shape_rows, 1)}, 1);
    const auto flow = torch::mse_loss(velocity, target - x0);
    loss = loss + flow;
    if (vel_loss) {
      const auto vel = velocity_loss(shape_estimate, shape_x1);
      loss = loss + lambda_vel * vel;
      vel_value = vel.item<double>();
    }
    clock.start("backward");
    optimizer.zero_grad();
    loss.backward();
    clock.start("optimizer");
    optimizer.step();
    clock.start("average");
    average.update(step);
    clock.stop();
    reg_value = reg.item<double>();
    flow_value = flow.item<double>();
    meter.step(step, {{"cls", cls_value}, {"reg", reg_value}, {"flow", flow_value}, {"vel", vel_value}});
  }
  average.copy_to_parameters();
  model->planner->eval();
  model->executor->eval();
  torch::NoGradGuard no_grad;
  // Greedy codes of the planner against the tokenizer's, on the first 512 samples.
  auto token_accuracy_on = [&](const ObservationTensors& observations, const torch::Tensor& codes) {
    const auto planned = model->planner->plan(observations.rows(torch::arange(std::min<int64_t>(observations.size(), 512))));
    return planned.logits.argmax(2).eq(codes.narrow(0, 0, planned.logits.size(0))).to(torch::kFloat64).mean().item<double>();
  };
  const double token_accuracy = token_accuracy_on(samples.observations, codes_all);
  model->metrics = {{"samples", static_cast<double>(samples.observations.size())},
                    {"tokenizer_mae", tokens.reconstruction_mae},
                    // Waypoint 0 of an anchored chunk is the observed pose: only the
                    // horizon's waypoints are actions the tokens stand for.
                    {"compression_ratio", static_cast<double>(horizon * kWaypointDims) /
                                              static_cast<double>(config.integer("tokenizer.levels"))},
                    {"restarted_codes", static_cast<double>(tokens.restarted_codes)},
                    {"final_cls", cls_value},
                    {"final_reg", reg_value},
                    {"final_flow", flow_value},
                    {"final_vel", vel_value},
                    {"token_accuracy_greedy", token_accuracy},
                    {"train_seconds", meter.seconds()},
                    {"image_size", static_cast<double>(model->image_size)},
                    {"control_hz", model->control_hz},
                    {"z_pose_dims", variant_.saf ? 10.0 : 0.0}};
  for (std::size_t level = 0; level < tokens.perplexity.size(); ++level) {
    model->metrics.push_back({"perplexity_level" + std::to_string(level + 1), tokens.perplexity[level]});
  }
  for (auto& stage : clock.seconds_by_stage()) model->metrics.push_back(std::move(stage));
  std::optional<SampleSet> held;
  if (!split.held_out.demos.empty()) {
    held = held_out_samples(split.held_out, config, model->frame.anchored());
    if (model->relative_to_pose()) held->chunks = chunks_relative_to_first_pose(held->chunks);
    const auto held_codes = model->tokenizer->codes(model->shape.apply(shapes_of(held->chunks, variant_.saf, model->saf_options()).shapes));
    model->metrics.push_back({"heldout_token_accuracy", token_accuracy_on(held->observations, held_codes)});
  }
  object_supervision.append_metrics(model->metrics, encoder, held ? &held->observations : nullptr);
  model_ = std::move(model);
  append_held_out_metrics(model_->metrics, *this, split.held_out);
  return {model_->metrics};
}

void GamPolicy::save(const std::string& directory) const {
  if (!model_) throw std::runtime_error(variant_.name + ": save() before train() or load()");
  const std::filesystem::path dir(directory);
  std::filesystem::create_directories(dir);
  torch::serialize::OutputArchive archive, tokenizer, planner, executor;
  model_->tokenizer->save(tokenizer);
  model_->planner->save(planner);
  model_->executor->save(executor);
  archive.write("tokenizer", tokenizer);
  archive.write("planner", planner);
  archive.write("executor", executor);
  model_->shape.write(archive, "shape");
  model_->z_time.write(archive, "z_time");
  if (variant_.saf) model_->z_pose.write(archive, "z_pose");
  archive.save_to((dir / "weights.pt").string());
  write_manifest(dir, make_manifest(variant_.name, model_->data_key, model_->config, model_->metrics));
}

void GamPolicy::load(const std::string& directory) {
  const CheckpointManifest manifest = read_manifest(directory, variant_.name);
  const Config config = manifest_config(config_schema(), manifest, directory);
  auto model = std::make_unique<Model>(config, config.string("observation") == "rgb", variant_.saf);
  model->data_key = manifest.data_key;
  for (const auto& [name, value] : manifest.metrics) {
    model->metrics.push_back({name, value});
    if (name == "image_size") model->image_size = static_cast<int64_t>(value);
  }
  model->control_hz = checkpoint_rate(model->metrics, directory);
  torch::serialize::InputArchive archive, tokenizer, planner, executor;
  archive.load_from((std::filesystem::path(directory) / "weights.pt").string());
  archive.read("tokenizer", tokenizer);
  archive.read("planner", planner);
  archive.read("executor", executor);
  model->tokenizer->load(tokenizer);
  model->planner->load(planner);
  model->executor->load(executor);
  model->planner->encoder->check_loaded_layout(directory);
  model->shape.read(archive, "shape");
  model->z_time.read(archive, "z_time");
  if (variant_.saf) model->z_pose.read(archive, "z_pose");
  model->planner->eval();
  model->executor->eval();
  torch::set_num_threads(static_cast<int>(config.integer("train.threads")));
  model_ = std::move(model);
}

void GamPolicy::reset(const EpisodeInfo& episode) {
  if (!model_) throw std::runtime_error(variant_.name + ": reset() before train() or load()");
  check_episode_rate(variant_.name, model_->control_hz, episode);
  // The flow's noise comes from the episode seed alone: the same episode gives the same actions.
  model_->noise = at::detail::createCPUGenerator(episode.seed * 0x9E3779B97F4A7C15ull + 0x5EEDull);
  model_->h_intent.clear();
  model_->observed.reset();
}

ActionChunk GamPolicy::act(const Observation& observation) {
  if (!model_) throw std::runtime_error(variant_.name + ": act() before train() or load()");
  torch::NoGradGuard no_grad;
  const bool rgb = model_->config.string("observation") == "rgb";
  const bool wrist = observes_wrist_camera();
  if (rgb) check_frame_sizes(variant_.name, observation, model_->image_size, wrist);
  const PlannerOutput plan = model_->planner->plan(model_->observed.next(observation));
  const auto noise = model_->config.real("inference.noise_scale") *
                     torch::randn({1, model_->executor_rows(), kContinuousWaypointDims}, model_->noise, torch::kFloat32);
  const auto x1 = model_->executor->sample(noise, plan.h_intent, model_->config.integer("inference.flow_steps"));
  const int64_t shape_rows = model_->chunk_length();
  auto chunk = from_continuous_waypoints(model_->shape.invert(x1.narrow(1, 0, shape_rows)).to(torch::kFloat64));
  if (variant_.saf) {
    const auto z_pose = model_->zpose_in_flow() ? x1.select(1, shape_rows) : plan.z_pose;
    SafFrame predicted = zpose_to_frame(model_->z_pose.invert(z_pose).to(torch::kFloat64));
    const bool upright = keeps_upright(model_->saf_options().axes);
    if (upright) predicted.basis = nearest_upright_basis(predicted.basis);
    if (model_->keeps_observed_pose()) {
      const auto pose = observed_pose(observation);
      const SafFrame frame = model_->frame.anchor == ChunkAnchor::pose
                                 ? anchored_frame(chunk, predicted.sigma, pose, upright)
                                 : position_anchored_frame(chunk, predicted, pose);
      // Waypoint 0 of an anchored chunk is where the arm already is: not an action.
      chunk = decanonicalize(chunk, frame).narrow(1, 1, chunk.size(1) - 1);
    } else {
      chunk = decanonicalize(chunk, predicted);
    }
  } else if (model_->relative_to_pose()) {
    chunk = chunks_from_pose_frame(chunk, observed_pose(observation));
  }
  const auto h = plan.h_intent.contiguous();
  model_->h_intent.assign(h.data_ptr<float>(), h.data_ptr<float>() + h.numel());
  return to_actions(chunk[0], model_->config.integer("execute_steps"));
}

std::vector<float> GamPolicy::embedding() const { return model_ ? model_->h_intent : std::vector<float>{}; }

int GamPolicy::observed_image_size() const { return model_ ? static_cast<int>(model_->image_size) : 0; }

bool GamPolicy::observes_wrist_camera() const { return model_ && reads_wrist_camera(model_->config); }

}  // namespace gambench::policy_core
