#include "policy_core/gam_policy.hpp"

#include <filesystem>

#include "gam_model.hpp"
#include "policy_core/checkpoint.hpp"

namespace gambench::policy_core {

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
  auto model = std::make_unique<GamModel>(config, config.string("observation") == "rgb", variant_.saf);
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
