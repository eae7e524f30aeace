// GamPolicy::train: the tokenizer (stage 1), then the planner and executor jointly
// (stage 2), then the metrics the checkpoint records.
#include <optional>

#include "gam_model.hpp"
#include "policy_core/alp.hpp"
#include "policy_core/gam_policy.hpp"
#include "policy_core/held_out.hpp"
#include "policy_core/object_probe.hpp"

namespace gambench::policy_core {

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

// Samples with their chunks in the frame the model learns them in.
SampleSet in_model_frame(const GamModel& model, SampleSet samples) {
  if (model.relative_to_pose()) samples.chunks = chunks_relative_to_first_pose(samples.chunks);
  return samples;
}

// Every training sample's targets, in the model's normalised units.
struct TrainingTargets {
  torch::Tensor shapes;  // the flow's shape rows (x1)
  torch::Tensor z_pose;  // undefined without SAF
  torch::Tensor z_time;  // the chunk's arc length
  torch::Tensor codes;   // the tokenizer's codes of `shapes`
  torch::Tensor flow;    // what the executor generates: the shape, then z_pose where drawn there
};

// Fits the model's shape, z_pose and z_time normalisers on `chunks`, and applies them.
TrainingTargets fit_targets(GamModel& model, const torch::Tensor& chunks) {
  const Shapes shapes = shapes_of(chunks, model.saf, model.saf_options());
  model.shape = Normalizer::fit(shapes.shapes, 1, kOutputStdFloor);
  TrainingTargets targets;
  targets.shapes = model.shape.apply(shapes.shapes);
  if (model.saf) {
    model.z_pose = Normalizer::fit(shapes.z_pose, 1, kOutputStdFloor);
    targets.z_pose = model.z_pose.apply(shapes.z_pose);
  }
  const auto arc = cumulative_arc_length(chunks.to(torch::kFloat64)).select(1, -1).unsqueeze(1).to(torch::kFloat32);
  model.z_time = Normalizer::fit(arc, 1, kOutputStdFloor);
  targets.z_time = model.z_time.apply(arc);
  return targets;
}

// The last value of each loss term, for the progress line and the metrics.
struct LossValues {
  double cls = 0, reg = 0, flow = 0, vel = 0;
};

// Stage 2's settings, read once.
struct JointSettings {
  explicit JointSettings(const Config& config)
      : peaks{config.real("train.trunk_learning_rate"), config.real("train.executor_learning_rate")},
        steps(config.integer("train.steps")),
        batch(config.integer("train.batch_size")),
        codebook_size(config.integer("tokenizer.codebook_size")),
        image_shift(config.integer("train.image_shift")),
        warmup(config.integer("train.warmup")),
        cosine_floor(config.real("train.cosine_floor")),
        planned_code_rate(config.real("train.planned_code_rate")),
        lambda_cls(config.real("loss.lambda_cls")),
        lambda_reg(config.real("loss.lambda_reg")),
        lambda_vel(config.real("loss.lambda_vel")),
        plan_loss(config.boolean("loss.plan")),
        vel_loss(config.boolean("loss.vel")) {}

  std::vector<double> peaks;  // of the trunk's and the executor's parameter groups
  int64_t steps, batch, codebook_size, image_shift, warmup;
  double cosine_floor, planned_code_rate, lambda_cls, lambda_reg, lambda_vel;
  bool plan_loss, vel_loss;
};

// Stage 2: the planner and executor, trained jointly on the tokenizer's codes; the
// object probe learns with the planner. One generator draws every batch's randomness.
class JointTraining final {
 public:
  JointTraining(GamModel& model, bool alp, const SampleSet& samples, const TrainingTargets& targets,
                std::uint64_t seed, StageClock& clock)
      : model_(model),
        alp_(alp),
        samples_(samples),
        targets_(targets),
        clock_(clock),
        settings_(model.config),
        encoder_(*model.planner->encoder),
        object_supervision_(model.config.real("loss.object_probe"), encoder_, model.config.integer("model.width"),
                            samples.observations.objects.size(1)),
        optimizer_({torch::optim::OptimizerParamGroup(
                        object_supervision_.with_probe_parameters(model.planner->parameters())),
                    torch::optim::OptimizerParamGroup(model.executor->parameters())},
                   torch::optim::AdamWOptions(settings_.peaks[0])
                       .betas({0.9, 0.95})
                       .weight_decay(model.config.real("train.weight_decay"))),
        generator_(at::detail::createCPUGenerator(seed + 1)),
        average_(optimizer_, model.config.real("train.ema_decay")) {}

  // Every step, or until a stop is requested; leaves the averaged weights, in eval mode.
  void run(Progress& progress) {
    TrainingMeter meter(progress, "policy", settings_.steps, settings_.batch);
    model_.planner->train();
    model_.executor->train();
    for (int64_t step = 1; step <= settings_.steps && !progress.stop_requested(); ++step) {
      train_step(step);
      meter.step(step, {{"cls", losses_.cls}, {"reg", losses_.reg}, {"flow", losses_.flow}, {"vel", losses_.vel}});
    }
    average_.copy_to_parameters();
    model_.planner->eval();
    model_.executor->eval();
    seconds_ = meter.seconds();
  }

  const LossValues& losses() const { return losses_; }
  double seconds() const { return seconds_; }
  ObjectSupervision& object_supervision() { return object_supervision_; }
  ObservationEncoderImpl& encoder() { return encoder_; }

 private:
  void train_step(int64_t step);
  torch::Tensor mixed_codes(const torch::Tensor& context, const torch::Tensor& codes);
  struct Terms {
    torch::Tensor loss, reg;
  };
  Terms planner_terms(const PlannerOutput& plan, const torch::Tensor& codes, const torch::Tensor& index);
  torch::Tensor plus_executor_losses(torch::Tensor loss, const torch::Tensor& x1, const torch::Tensor& h_intent);

  GamModel& model_;
  bool alp_;
  const SampleSet& samples_;
  const TrainingTargets& targets_;
  StageClock& clock_;
  JointSettings settings_;
  ObservationEncoderImpl& encoder_;
  ObjectSupervision object_supervision_;
  torch::optim::AdamW optimizer_;
  at::Generator generator_;
  ParameterAverage average_;
  LossValues losses_;
  double seconds_ = 0;
};

void JointTraining::train_step(int64_t step) {
  clock_.start("batch");
  set_learning_rates(optimizer_, settings_.peaks,
                     learning_rate_factor(step, settings_.steps, settings_.warmup, settings_.cosine_floor));
  const auto index = torch::randint(samples_.observations.size(), {settings_.batch}, generator_, torch::kLong);
  const auto codes = targets_.codes.index_select(0, index);
  const auto x1 = targets_.flow.index_select(0, index);
  const ObservationTensors observations =
      with_shifted_frames(samples_.observations.rows(index), settings_.image_shift, generator_);
  // One encoding serves both planner passes: the CNN is most of an rgb step.
  clock_.start("planner");
  const auto context = encoder_.forward(observations);
  const auto given_codes = mixed_codes(context, codes);
  // The cross-entropy always targets the tokenizer's codes; the prefix it is
  // conditioned on, and h_intent, come from the mixed codes.
  clock_.start("planner");
  const PlannerOutput plan = model_.planner->forward_from_context(context, given_codes);
  const Terms planner = planner_terms(plan, codes, index);
  auto loss = planner.loss + object_supervision_.loss(encoder_, context, observations);
  loss = plus_executor_losses(loss, x1, plan.h_intent);
  clock_.start("backward");
  optimizer_.zero_grad();
  loss.backward();
  clock_.start("optimizer");
  optimizer_.step();
  clock_.start("average");
  average_.update(step);
  clock_.stop();
  losses_.reg = planner.reg.item<double>();
}

// The tokenizer's codes, with a planned_code_rate share of the rows replaced by the
// planner's own greedy codes (scheduled sampling).
torch::Tensor JointTraining::mixed_codes(const torch::Tensor& context, const torch::Tensor& codes) {
  if (settings_.planned_code_rate <= 0) return codes;
  // Only the sampled rows need the planner's own codes (rows are independent: no
  // batch statistics, no dropout), so the no-grad pass runs on those alone.
  const auto rows =
      torch::rand({settings_.batch}, generator_, torch::kFloat32).lt(settings_.planned_code_rate).nonzero().squeeze(1);
  if (rows.numel() == 0) return codes;
  clock_.start("planner_no_grad");
  torch::NoGradGuard no_grad;
  const auto planned =
      model_.planner->forward_from_context(context.detach().index_select(0, rows), codes.index_select(0, rows))
          .logits.argmax(2);
  return codes.index_copy(0, rows, planned);
}

// lambda_cls x the token cross-entropy (with L_plan), plus lambda_reg x the z_time
// (and z_pose) regression.
JointTraining::Terms JointTraining::planner_terms(const PlannerOutput& plan, const torch::Tensor& codes,
                                                  const torch::Tensor& index) {
  auto loss = torch::zeros({});
  if (settings_.plan_loss) {
    const auto cls = torch::nn::functional::cross_entropy(plan.logits.reshape({-1, settings_.codebook_size}),
                                                          codes.reshape({-1}));
    loss = loss + settings_.lambda_cls * cls;
    losses_.cls = cls.item<double>();
  }
  auto reg = torch::mse_loss(plan.z_time, targets_.z_time.index_select(0, index));
  if (model_.saf) reg = reg + torch::mse_loss(plan.z_pose, targets_.z_pose.index_select(0, index));
  return {loss + settings_.lambda_reg * reg, reg};
}

// `loss` plus the flow-matching loss (to the ALP target where ALP is on) and, with
// L_vel, lambda_vel x the velocity-profile loss, on one batch.
torch::Tensor JointTraining::plus_executor_losses(torch::Tensor loss, const torch::Tensor& x1,
                                                  const torch::Tensor& h_intent) {
  clock_.start("executor");
  const int64_t batch = x1.size(0), shape_rows = model_.chunk_length();
  const auto t = torch::rand({batch}, generator_, torch::kFloat32);
  const auto x0 = torch::randn(x1.sizes(), generator_, torch::kFloat32);
  const auto tt = t.view({batch, 1, 1});
  const auto x_t = (1 - tt) * x0 + tt * x1;
  const auto velocity = model_.executor->forward(x_t, t, h_intent);
  const auto estimate = x_t + (1 - tt) * velocity;  // the executor's current x1
  clock_.start("alp_and_losses");
  // ALP and L_vel concern the waypoints only, not a z_pose row.
  const auto shape_x1 = x1.narrow(1, 0, shape_rows), shape_estimate = estimate.narrow(1, 0, shape_rows);
  auto target = alp_ ? alp_target(shape_x1, shape_estimate) : shape_x1;
  if (model_.zpose_in_flow()) target = torch::cat({target, x1.narrow(1, shape_rows, 1)}, 1);
  const auto flow = torch::mse_loss(velocity, target - x0);
  loss = loss + flow;
  losses_.flow = flow.item<double>();
  if (settings_.vel_loss) {
    const auto vel = velocity_loss(shape_estimate, shape_x1);
    loss = loss + settings_.lambda_vel * vel;
    losses_.vel = vel.item<double>();
  }
  return loss;
}

// Greedy codes of the planner against `codes`, on the first 512 samples.
double greedy_token_accuracy(GamModel& model, const ObservationTensors& observations, const torch::Tensor& codes) {
  const auto planned = model.planner->plan(observations.rows(torch::arange(std::min<int64_t>(observations.size(), 512))));
  return planned.logits.argmax(2).eq(codes.narrow(0, 0, planned.logits.size(0))).to(torch::kFloat64).mean().item<double>();
}

std::vector<NamedValue> training_metrics(const GamModel& model, const SampleSet& samples, const TokenizerMetrics& tokens,
                                         const JointTraining& joint, double token_accuracy) {
  const LossValues& losses = joint.losses();
  std::vector<NamedValue> metrics{
      {"samples", static_cast<double>(samples.observations.size())},
      {"tokenizer_mae", tokens.reconstruction_mae},
      // Waypoint 0 of an anchored chunk is the observed pose: only the horizon's
      // waypoints are actions the tokens stand for.
      {"compression_ratio", static_cast<double>(model.config.integer("horizon") * kWaypointDims) /
                                static_cast<double>(model.config.integer("tokenizer.levels"))},
      {"restarted_codes", static_cast<double>(tokens.restarted_codes)},
      {"final_cls", losses.cls},
      {"final_reg", losses.reg},
      {"final_flow", losses.flow},
      {"final_vel", losses.vel},
      {"token_accuracy_greedy", token_accuracy},
      {"train_seconds", joint.seconds()},
      {"image_size", static_cast<double>(model.image_size)},
      {"control_hz", model.control_hz},
      {"z_pose_dims", model.saf ? 10.0 : 0.0}};
  for (std::size_t level = 0; level < tokens.perplexity.size(); ++level) {
    metrics.push_back({"perplexity_level" + std::to_string(level + 1), tokens.perplexity[level]});
  }
  return metrics;
}

// The planner's token accuracy and the object probe's error on the held-out demos.
void append_planner_held_out_metrics(GamModel& model, const Dataset& held_out, JointTraining& joint) {
  std::optional<SampleSet> held;
  if (!held_out.demos.empty()) {
    held = in_model_frame(model, held_out_samples(held_out, model.config, model.frame.anchored()));
    const auto held_codes =
        model.tokenizer->codes(model.shape.apply(shapes_of(held->chunks, model.saf, model.saf_options()).shapes));
    model.metrics.push_back({"heldout_token_accuracy", greedy_token_accuracy(model, held->observations, held_codes)});
  }
  joint.object_supervision().append_metrics(model.metrics, joint.encoder(), held ? &held->observations : nullptr);
}

}  // namespace

TrainSummary GamPolicy::train(const Dataset& data, const Config& config, Progress& progress) {
  frame_options(config);  // refuses a frame the observations cannot support, before any work
  const std::uint64_t seed = begin_training(config);
  const bool rgb = config.string("observation") == "rgb";
  // Building the model draws torch's randomness; the samples draw none of it.
  auto model = std::make_unique<GamModel>(config, rgb, variant_.saf);
  const DemoSplit split = split_held_out(data);
  const SampleSet samples = in_model_frame(*model, training_samples(split.train, config, model->frame.anchored(), seed));
  model->data_key = data.key;
  model->control_hz = demonstration_rate(split.train);
  if (rgb) model->image_size = samples.observations.images.size(1);
  model->planner->encoder->fit_normalization(samples.observations);
  TrainingTargets targets = fit_targets(*model, samples.chunks);

  // Stage 1: the tokenizer, whose codes label every sample.
  StageClock clock;
  clock.start("tokenizer");
  const TokenizerMetrics tokens = train_tokenizer(model->tokenizer, targets.shapes, seed, progress);
  targets.codes = model->tokenizer->codes(targets.shapes);
  targets.flow = model->zpose_in_flow() ? torch::cat({targets.shapes, targets.z_pose.unsqueeze(1)}, 1) : targets.shapes;

  JointTraining joint(*model, variant_.alp, samples, targets, seed, clock);
  joint.run(progress);
  torch::NoGradGuard no_grad;
  const double token_accuracy = greedy_token_accuracy(*model, samples.observations, targets.codes);
  model->metrics = training_metrics(*model, samples, tokens, joint, token_accuracy);
  for (auto& stage : clock.seconds_by_stage()) model->metrics.push_back(std::move(stage));
  append_planner_held_out_metrics(*model, split.held_out, joint);
  model_ = std::move(model);
  append_held_out_metrics(model_->metrics, *this, split.held_out);
  return {model_->metrics};
}

}  // namespace gambench::policy_core
