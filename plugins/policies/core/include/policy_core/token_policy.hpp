// A policy whose chunk is a token sequence, on GAM's encoder and trunk: the tokenizer
// baselines (FAST, BEAST, per-dimension bins). The chunk is the one the GAM rows and
// the regression learn (horizon, frame and anchor options alike), in the continuous
// 10-D waypoint form; a ChunkTokenizer turns it into tokens and back. A TokenDecoder
// predicts the tokens autoregressively (teacher forcing in training, greedy decoding
// in act()). A generated sequence that does not decode is an invalid decode, counted:
// the policy executes the tokenizer's repair of it, or else holds its observed pose.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <gambench/policy.hpp>
#include <memory>
#include <optional>
#include <torch/torch.h>

namespace gambench::policy_core {

class ChunkTokenizer {
 public:
  virtual ~ChunkTokenizer() = default;
  // Fits on the training chunks (each waypoints x 10), reading the tokenizer's keys.
  virtual void fit(const std::vector<Eigen::MatrixXd>& chunks, const Config& config) = 0;
  virtual int64_t vocabulary() const = 0;
  // FAST's sequences differ in length (the decoder predicts an end token after them);
  // the others always give `fixed_length()` tokens.
  virtual bool variable_length() const = 0;
  virtual std::vector<int> encode(const Eigen::MatrixXd& chunk) const = 0;
  virtual std::optional<Eigen::MatrixXd> decode(const std::vector<int>& tokens) const = 0;
  // What a sequence that does not decode executes, if the tokenizer can make a chunk of
  // it; nothing, and the policy holds its observed pose.
  virtual std::optional<Eigen::MatrixXd> repaired(const std::vector<int>& /*tokens*/) const { return std::nullopt; }
  // The fitted state in a checkpoint, and back (with the config it was trained with).
  virtual void save(torch::serialize::OutputArchive& archive) const = 0;
  virtual void load(torch::serialize::InputArchive& archive, const Config& config, Eigen::Index waypoints) = 0;
};

struct TokenPolicyVariant {
  std::string name;  // plugin name, written into and checked against checkpoints
  std::function<std::unique_ptr<ChunkTokenizer>()> make_tokenizer;
  std::function<void(ConfigSchema&)> add_tokenizer_keys;
  // The default of `tokens.waypoints`: tokenize only the executed waypoints
  // (execute_steps of the horizon) where the whole horizon would make the sequence too
  // long (the bins: one token per value).
  bool executed_waypoints_by_default = false;
};

class TokenPolicy : public Policy {
 public:
  explicit TokenPolicy(TokenPolicyVariant variant);
  ~TokenPolicy() override;

  ConfigSchema config_schema() const override;
  TrainSummary train(const Dataset& data, const Config& config, Progress& progress) override;
  void save(const std::string& directory) const override;
  void load(const std::string& directory) override;
  void reset(const EpisodeInfo& episode) override;
  ActionChunk act(const Observation& observation) override;
  std::vector<float> embedding() const override;
  int observed_image_size() const override;
  bool observes_wrist_camera() const override;

  // act() calls whose tokens did not decode, since the last load() or train().
  int64_t invalid_decodes() const;

 private:
  struct Model;
  TokenPolicyVariant variant_;
  std::unique_ptr<Model> model_;
};

// Tokens of a chunk as the decoder's row: `tokens` then the end token
// (`vocabulary`) up to `levels`. Throws std::invalid_argument when longer than levels.
std::vector<int64_t> padded_tokens(const std::vector<int>& tokens, int64_t levels, int64_t vocabulary);
// The decoder's row back to tokens: up to the first end token where `variable_length`,
// else all of it.
std::vector<int> unpadded_tokens(const std::vector<int64_t>& row, int64_t vocabulary, bool variable_length);

}  // namespace gambench::policy_core
