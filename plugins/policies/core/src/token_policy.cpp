#include "policy_core/token_policy.hpp"

#include <chrono>
#include <filesystem>
#include <stdexcept>

#include "policy_core/chunk_frame.hpp"
#include "policy_core/held_out.hpp"
#include "policy_core/object_probe.hpp"
#include "policy_core/rotation.hpp"
#include "policy_core/saf.hpp"
#include "policy_core/samples.hpp"
#include "policy_core/token_decoder.hpp"
#include "policy_core/training.hpp"

namespace gambench::policy_core {

std::vector<int64_t> padded_tokens(const std::vector<int>& tokens, int64_t levels, int64_t vocabulary) {
  if (static_cast<int64_t>(tokens.size()) > levels) {
    throw std::invalid_argument("padded_tokens: " + std::to_string(tokens.size()) + " tokens for " +
                                std::to_string(levels) + " positions");
  }
  std::vector<int64_t> row(tokens.begin(), tokens.end());
  row.resize(static_cast<std::size_t>(levels), vocabulary);
  return row;
}

std::vector<int> unpadded_tokens(const std::vector<int64_t>& row, int64_t vocabulary, bool variable_length) {
  std::vector<int> tokens;
  for (const int64_t token : row) {
    if (variable_length && token == vocabulary) break;
    tokens.push_back(static_cast<int>(token));
  }
  return tokens;
}

struct TokenPolicy::Model {
  Config config;
  std::string data_key;
  std::vector<NamedValue> metrics;
  std::unique_ptr<ChunkTokenizer> tokenizer;
  FrameOptions frame;
  int64_t levels, waypoints;  // decoder positions; waypoints per tokenized chunk
  TokenDecoder decoder{nullptr};
  int64_t image_size = 0;
  double control_hz = 0;
  EpisodeObservations observed;
  std::vector<float> h_intent;
  double last_gripper = 1.0;  // what an invalid decode keeps commanding
  int64_t invalid_decodes = 0, act_calls = 0;
  double act_seconds = 0;

  Model(const Config& c, std::unique_ptr<ChunkTokenizer> t, int64_t decoder_positions, int64_t chunk_waypoints, bool rgb)
      : config(c), tokenizer(std::move(t)), frame(frame_options(c)), levels(decoder_positions),
        waypoints(chunk_waypoints), observed(episode_observations(c)) {
    decoder = TokenDecoder(TokenDecoderOptions{c.integer("model.width"), c.integer("model.heads"),
                                               c.integer("model.trunk_layers"), levels, tokenizer->vocabulary() + 1, rgb,
                                               frame.gripper_observations, image_encoder_options(c)});
  }
  int64_t end_token() const { return tokenizer->vocabulary(); }
  // What greedy decoding stops at: the end token where lengths vary, else nothing (-1).
  int64_t stop_token() const { return tokenizer->variable_length() ? end_token() : -1; }
  // The tokenizer's round trip and the decoder's greedy token accuracy on the held-out
  // demos, and the object probe's error there.
  void append_held_out_token_metrics(const Dataset& held_out, ObjectSupervision& object_supervision);
};

namespace {

// Waypoints per tokenized chunk: the horizon, or only the executed ones.
int64_t chunk_waypoints(const Config& config) {
  return config.string("tokens.waypoints") == "executed" ? config.integer("execute_steps") : config.integer("horizon");
}

// (N, horizon [+1], 7) sample chunks as the (waypoints x 10) matrices the tokenizer
// sees: in the anchor's frame, continuous rotations, cut to `waypoints`.
std::vector<Eigen::MatrixXd> tokenizer_chunks(const torch::Tensor& chunks, const FrameOptions& frame, int64_t waypoints) {
  const auto framed = frame.anchored() ? chunks_relative_to_first_pose(chunks) : chunks;
  const auto continuous = to_continuous_waypoints(framed.to(torch::kFloat64)).narrow(1, 0, waypoints).contiguous();
  std::vector<Eigen::MatrixXd> out;
  out.reserve(static_cast<std::size_t>(continuous.size(0)));
  const auto values = continuous.accessor<double, 3>();
  for (int64_t i = 0; i < continuous.size(0); ++i) {
    Eigen::MatrixXd chunk(waypoints, kContinuousWaypointDims);
    for (int64_t w = 0; w < waypoints; ++w) {
      for (int64_t d = 0; d < kContinuousWaypointDims; ++d) chunk(w, d) = values[i][w][d];
    }
    out.push_back(std::move(chunk));
  }
  return out;
}

torch::Tensor to_tensor(const Eigen::MatrixXd& chunk) {
  auto tensor = torch::empty({1, chunk.rows(), chunk.cols()}, torch::kFloat64);
  auto values = tensor.accessor<double, 3>();
  for (Eigen::Index w = 0; w < chunk.rows(); ++w) {
    for (Eigen::Index d = 0; d < chunk.cols(); ++d) values[0][w][d] = chunk(w, d);
  }
  return tensor;
}

// Every chunk's tokens, padded with the end token to `levels` columns (a held-out
// sequence longer than every training one is cut to them).
torch::Tensor code_rows(const std::vector<std::vector<int>>& sequences, int64_t levels, int64_t end_token) {
  auto codes = torch::empty({static_cast<int64_t>(sequences.size()), levels}, torch::kLong);
  auto access = codes.accessor<int64_t, 2>();
  for (std::size_t i = 0; i < sequences.size(); ++i) {
    const auto& sequence = sequences[i];
    const auto kept = std::min<std::size_t>(sequence.size(), static_cast<std::size_t>(levels));
    const auto row = padded_tokens({sequence.begin(), sequence.begin() + static_cast<std::ptrdiff_t>(kept)}, levels, end_token);
    for (int64_t l = 0; l < levels; ++l) access[static_cast<int64_t>(i)][l] = row[static_cast<std::size_t>(l)];
  }
  return codes;
}

// Cross-entropy targets: the codes, with every position after a sequence's end token
// ignored (-100) where lengths vary.
torch::Tensor loss_targets(const torch::Tensor& codes, int64_t end_token, bool variable_length) {
  if (!variable_length) return codes;
  const auto is_end = codes.eq(end_token).to(torch::kLong);
  const auto ends_before = is_end.cumsum(1) - is_end;  // end tokens strictly before each position
  return codes.masked_fill(ends_before.gt(0), -100);
}

// Mean distance (cm) and angle (degrees) between the waypoints of two sets of
// continuous chunks (N, T, 10).
std::pair<double, double> waypoint_errors(const torch::Tensor& a, const torch::Tensor& b) {
  const double position = (a.narrow(2, 0, 3) - b.narrow(2, 0, 3)).norm(2, 2).mean().item<double>();
  const auto relative = sixd_to_matrix(a.narrow(2, 3, 6)).transpose(-1, -2).matmul(sixd_to_matrix(b.narrow(2, 3, 6)));
  const double angle = matrix_to_rotvec(relative).norm(2, 2).mean().item<double>();
  return {100.0 * position, angle * 180.0 / M_PI};
}

// The tokenizer's own round trip on `chunks`, whose tokens are `sequences`:
// reconstruction error and invalid decodes.
void append_tokenizer_metrics(std::vector<NamedValue>& metrics, const ChunkTokenizer& tokenizer,
                              const std::vector<Eigen::MatrixXd>& chunks, const std::vector<std::vector<int>>& sequences,
                              const std::string& prefix) {
  std::vector<torch::Tensor> original, decoded;
  int64_t invalid = 0;
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    const auto round_trip = tokenizer.decode(sequences[i]);
    if (!round_trip) {
      ++invalid;
      continue;
    }
    original.push_back(to_tensor(chunks[i]));
    decoded.push_back(to_tensor(*round_trip));
  }
  metrics.push_back({prefix + "tokenizer_invalid", static_cast<double>(invalid)});
  if (original.empty()) return;
  const auto [cm, degrees] = waypoint_errors(torch::cat(original), torch::cat(decoded));
  metrics.push_back({prefix + "tokenizer_position_error_cm", cm});
  metrics.push_back({prefix + "tokenizer_rotation_error_deg", degrees});
}

// The decoder's greedy tokens against `codes` on the first 512 rows, over the
// positions up to and including each sequence's end.
double greedy_token_accuracy(TokenDecoder& decoder, const ObservationTensors& observations, const torch::Tensor& codes,
                             const torch::Tensor& targets, int64_t stop_token) {
  const auto rows = torch::arange(std::min<int64_t>(observations.size(), 512));
  const auto decoded = decoder->greedy(observations.rows(rows), stop_token).tokens;
  const auto counted = targets.index_select(0, rows).ne(-100);
  return decoded.eq(codes.index_select(0, rows)).logical_and(counted).sum().item<double>() /
         std::max(1.0, counted.sum().item<double>());
}

}  // namespace

void TokenPolicy::Model::append_held_out_token_metrics(const Dataset& held_out, ObjectSupervision& object_supervision) {
  std::optional<SampleSet> held;
  if (!held_out.demos.empty()) {
    held = held_out_samples(held_out, config, frame.anchored());
    const auto chunks = tokenizer_chunks(held->chunks, frame, waypoints);
    std::vector<std::vector<int>> sequences;
    for (const auto& chunk : chunks) sequences.push_back(tokenizer->encode(chunk));
    append_tokenizer_metrics(metrics, *tokenizer, chunks, sequences, "heldout_");
    const auto codes = code_rows(sequences, levels, end_token());
    const auto targets = loss_targets(codes, end_token(), tokenizer->variable_length());
    metrics.push_back(
        {"heldout_token_accuracy", greedy_token_accuracy(decoder, held->observations, codes, targets, stop_token())});
  }
  object_supervision.append_metrics(metrics, *decoder->encoder, held ? &held->observations : nullptr);
}

TokenPolicy::TokenPolicy(TokenPolicyVariant variant) : variant_(std::move(variant)) {}
TokenPolicy::~TokenPolicy() = default;

ConfigSchema TokenPolicy::config_schema() const {
  ConfigSchema schema;
  // GAM's schedule: the rows differ in the action representation only.
  add_common_keys(schema, TrainingSchedule{.steps = 5000, .batch_size = 256, .warmup = 50, .ema_decay = 0.996});
  add_frame_keys(schema, /*saf=*/false);
  schema.real("train.learning_rate", 2e-3, 0.0, 1.0, "peak AdamW learning rate (GAM's trunk rate)");
  schema.choice("tokens.waypoints", variant_.executed_waypoints_by_default ? "executed" : "horizon",
                {"horizon", "executed"},
                "waypoints each token sequence encodes: the whole horizon, or the execute_steps executed before "
                "replanning");
  variant_.add_tokenizer_keys(schema);
  return schema;
}

namespace {

struct DecoderFit {
  double final_cls = 0, seconds = 0;
};

// The token cross-entropy under teacher forcing, on the positions up to each
// sequence's end, with GAM's optimiser, schedule and weight average; the object probe
// learns with it.
DecoderFit fit_decoder(TokenDecoder& decoder, const Config& config, const SampleSet& samples, const torch::Tensor& codes,
                       const torch::Tensor& targets, std::uint64_t seed, ObjectSupervision& object_supervision,
                       Progress& progress) {
  const double peak = config.real("train.learning_rate");
  torch::optim::AdamW optimizer(object_supervision.with_probe_parameters(decoder->parameters()),
                                torch::optim::AdamWOptions(peak).betas({0.9, 0.95}).weight_decay(config.real("train.weight_decay")));
  const int64_t steps = config.integer("train.steps"), batch = config.integer("train.batch_size");
  const int64_t levels = codes.size(1);
  auto generator = at::detail::createCPUGenerator(seed + 1);
  ParameterAverage average(optimizer, config.real("train.ema_decay"));
  TrainingMeter meter(progress, "tokens", steps, batch);
  DecoderFit fit;
  decoder->train();
  for (int64_t step = 1; step <= steps && !progress.stop_requested(); ++step) {
    set_learning_rates(optimizer, {peak},
                       learning_rate_factor(step, steps, config.integer("train.warmup"), config.real("train.cosine_floor")));
    const auto index = torch::randint(codes.size(0), {batch}, generator, torch::kLong);
    const auto observations =
        with_shifted_frames(samples.observations.rows(index), config.integer("train.image_shift"), generator);
    const auto context = decoder->encoder->forward(observations);
    const auto wanted = targets.index_select(0, index);
    const auto counted = wanted.ne(-100);
    // Only the counted positions go through the head: FAST's padding is most of its rows.
    const auto states = decoder->states(context, codes.index_select(0, index)).narrow(1, 0, levels);
    const auto cls = torch::nn::functional::cross_entropy(decoder->logits(states.index({counted})), wanted.index({counted}));
    const auto loss = cls + object_supervision.loss(*decoder->encoder, context, observations);
    optimizer.zero_grad();
    loss.backward();
    optimizer.step();
    average.update(step);
    fit.final_cls = cls.item<double>();
    meter.step(step, {{"cls", fit.final_cls}});
  }
  average.copy_to_parameters();
  decoder->eval();
  fit.seconds = meter.seconds();
  return fit;
}

}  // namespace

TrainSummary TokenPolicy::train(const Dataset& data, const Config& config, Progress& progress) {
  const FrameOptions frame = frame_options(config);
  const std::uint64_t seed = begin_training(config);
  const bool rgb = config.string("observation") == "rgb";
  const DemoSplit split = split_held_out(data);
  const SampleSet samples = training_samples(split.train, config, frame.anchored(), seed);
  const int64_t waypoints = chunk_waypoints(config);
  const auto chunks = tokenizer_chunks(samples.chunks, frame, waypoints);
  auto tokenizer = variant_.make_tokenizer();
  tokenizer->fit(chunks, config);
  std::vector<std::vector<int>> sequences;
  std::size_t longest = 0, total = 0;
  for (const auto& chunk : chunks) {
    sequences.push_back(tokenizer->encode(chunk));
    longest = std::max(longest, sequences.back().size());
    total += sequences.back().size();
  }
  const int64_t levels = static_cast<int64_t>(longest) + (tokenizer->variable_length() ? 1 : 0);
  auto model = std::make_unique<Model>(config, std::move(tokenizer), levels, waypoints, rgb);
  model->data_key = data.key;
  model->control_hz = demonstration_rate(split.train);
  if (rgb) model->image_size = samples.observations.images.size(1);
  model->decoder->encoder->fit_normalization(samples.observations);
  const bool variable = model->tokenizer->variable_length();
  const auto codes = code_rows(sequences, levels, model->end_token());
  const auto targets = loss_targets(codes, model->end_token(), variable);
  ObjectSupervision object_supervision(config.real("loss.object_probe"), *model->decoder->encoder,
                                       config.integer("model.width"), samples.observations.objects.size(1));
  const DecoderFit fit = fit_decoder(model->decoder, config, samples, codes, targets, seed, object_supervision, progress);
  torch::NoGradGuard no_grad;
  const double mean_tokens = static_cast<double>(total) / static_cast<double>(std::max<std::size_t>(1, chunks.size()));
  model->metrics = {{"samples", static_cast<double>(chunks.size())},
                    {"tokens_per_chunk", mean_tokens},
                    {"max_tokens", static_cast<double>(levels)},
                    {"naive_tokens", static_cast<double>(waypoints * kContinuousWaypointDims)},
                    {"compression_ratio", static_cast<double>(waypoints * kContinuousWaypointDims) / std::max(1.0, mean_tokens)},
                    {"waypoints", static_cast<double>(waypoints)},
                    {"final_cls", fit.final_cls},
                    {"token_accuracy_greedy",
                     greedy_token_accuracy(model->decoder, samples.observations, codes, targets, model->stop_token())},
                    {"train_seconds", fit.seconds},
                    {"image_size", static_cast<double>(model->image_size)},
                    {"control_hz", model->control_hz}};
  model->append_held_out_token_metrics(split.held_out, object_supervision);
  model_ = std::move(model);
  append_held_out_metrics(model_->metrics, *this, split.held_out);
  if (model_->act_calls > 0) {
    model_->metrics.push_back({"act_latency_ms", 1000.0 * model_->act_seconds / static_cast<double>(model_->act_calls)});
    model_->metrics.push_back({"heldout_invalid_decodes", static_cast<double>(model_->invalid_decodes)});
  }
  model_->invalid_decodes = 0;
  return {model_->metrics};
}

void TokenPolicy::save(const std::string& directory) const {
  if (!model_) throw std::runtime_error(variant_.name + ": save() before train() or load()");
  const std::filesystem::path dir(directory);
  std::filesystem::create_directories(dir);
  torch::serialize::OutputArchive archive, decoder, tokenizer;
  model_->decoder->save(decoder);
  model_->tokenizer->save(tokenizer);
  archive.write("decoder", decoder);
  archive.write("tokenizer", tokenizer);
  archive.save_to((dir / "weights.pt").string());
  write_manifest(dir, make_manifest(variant_.name, model_->data_key, model_->config, model_->metrics));
}

namespace {

double required_metric(const std::vector<NamedValue>& metrics, const std::string& name, const std::string& directory) {
  for (const auto& [key, value] : metrics) {
    if (key == name) return value;
  }
  throw std::runtime_error("checkpoint " + directory + " has no '" + name + "' metric: it is not a token policy's");
}

}  // namespace

void TokenPolicy::load(const std::string& directory) {
  const CheckpointManifest manifest = read_manifest(directory, variant_.name);
  const Config config = manifest_config(config_schema(), manifest, directory);
  std::vector<NamedValue> metrics;
  for (const auto& [name, value] : manifest.metrics) metrics.push_back({name, value});
  const auto levels = static_cast<int64_t>(required_metric(metrics, "max_tokens", directory));
  const auto waypoints = static_cast<int64_t>(required_metric(metrics, "waypoints", directory));
  torch::serialize::InputArchive archive, decoder, tokenizer_archive;
  archive.load_from((std::filesystem::path(directory) / "weights.pt").string());
  archive.read("tokenizer", tokenizer_archive);
  auto tokenizer = variant_.make_tokenizer();
  tokenizer->load(tokenizer_archive, config, waypoints);
  auto model = std::make_unique<Model>(config, std::move(tokenizer), levels, waypoints,
                                       config.string("observation") == "rgb");
  model->data_key = manifest.data_key;
  model->metrics = std::move(metrics);
  model->image_size = static_cast<int64_t>(required_metric(model->metrics, "image_size", directory));
  model->control_hz = checkpoint_rate(model->metrics, directory);
  archive.read("decoder", decoder);
  model->decoder->load(decoder);
  model->decoder->encoder->check_loaded_layout(directory);
  model->decoder->eval();
  torch::set_num_threads(static_cast<int>(config.integer("train.threads")));
  model_ = std::move(model);
}

void TokenPolicy::reset(const EpisodeInfo& episode) {
  if (!model_) throw std::runtime_error(variant_.name + ": reset() before train() or load()");
  check_episode_rate(variant_.name, model_->control_hz, episode);
  model_->observed.reset();
  model_->h_intent.clear();
  model_->last_gripper = 1.0;
}

namespace {

// `decoded` (waypoints x 10, in the anchor's frame) as the actions to execute.
ActionChunk actions_of(const Eigen::MatrixXd& decoded, const Observation& observation, bool anchored,
                       int64_t execute_steps) {
  auto chunk = from_continuous_waypoints(to_tensor(decoded));
  if (anchored) chunk = chunks_from_pose_frame(chunk, observed_pose(observation));
  return to_actions(chunk[0].to(torch::kFloat32), execute_steps);
}

// What an invalid decode executes: the observed pose, held, with the last gripper command.
ActionChunk held_pose(const Observation& observation, double gripper, int64_t execute_steps) {
  const auto pose = observed_pose(observation)[0];
  Action hold;
  for (int i = 0; i < 3; ++i) {
    hold.position[static_cast<std::size_t>(i)] = pose[i].item<double>();
    hold.rotation[static_cast<std::size_t>(i)] = pose[3 + i].item<double>();
  }
  hold.gripper = gripper;
  return ActionChunk(static_cast<std::size_t>(execute_steps), hold);
}

}  // namespace

ActionChunk TokenPolicy::act(const Observation& observation) {
  if (!model_) throw std::runtime_error(variant_.name + ": act() before train() or load()");
  torch::NoGradGuard no_grad;
  const auto start = std::chrono::steady_clock::now();
  Model& m = *model_;
  if (m.image_size > 0) check_frame_sizes(variant_.name, observation, m.image_size, observes_wrist_camera());
  const TokenDecoderImpl::Decoded plan = m.decoder->greedy(m.observed.next(observation), m.stop_token());
  const auto greedy = plan.tokens[0].contiguous();
  const std::vector<int64_t> row(greedy.data_ptr<int64_t>(), greedy.data_ptr<int64_t>() + greedy.numel());
  const auto tokens = unpadded_tokens(row, m.end_token(), m.tokenizer->variable_length());
  auto decoded = m.tokenizer->decode(tokens);
  if (!decoded || !decoded->allFinite()) {
    ++m.invalid_decodes;
    decoded = m.tokenizer->repaired(tokens);
  }
  const int64_t execute_steps = m.config.integer("execute_steps");
  ActionChunk actions;
  if (decoded && decoded->allFinite()) {
    actions = actions_of(*decoded, observation, m.frame.anchored(), execute_steps);
    m.last_gripper = actions.back().gripper;
  } else {
    actions = held_pose(observation, m.last_gripper, execute_steps);
  }
  const auto h = plan.hidden.contiguous();
  m.h_intent.assign(h.data_ptr<float>(), h.data_ptr<float>() + h.numel());
  m.act_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ++m.act_calls;
  return actions;
}

std::vector<float> TokenPolicy::embedding() const { return model_ ? model_->h_intent : std::vector<float>{}; }

int TokenPolicy::observed_image_size() const { return model_ ? static_cast<int>(model_->image_size) : 0; }

bool TokenPolicy::observes_wrist_camera() const { return model_ && reads_wrist_camera(model_->config); }

int64_t TokenPolicy::invalid_decodes() const { return model_ ? model_->invalid_decodes : 0; }

}  // namespace gambench::policy_core
