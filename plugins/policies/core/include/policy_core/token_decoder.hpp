// The token baselines' model: GAM's observation encoder and trunk, followed by a token
// sequence predicted autoregressively, as a language model does: one token embedding
// and one output head shared by every position, learnt positions, causal over the
// tokens. (GAM's planner has an embedding and a head per level; at its 3 levels that
// is cheap, at FAST's hundred-odd positions it is most of the model.)
#pragma once

#include <torch/torch.h>

#include "policy_core/observation_encoder.hpp"

namespace gambench::policy_core {

struct TokenDecoderOptions {
  int64_t width = 64;
  int64_t heads = 4;
  int64_t layers = 2;
  int64_t positions = 1;   // the longest sequence, with its end token
  int64_t vocabulary = 2;  // the tokens, the end token included
  bool rgb = false;
  bool gripper_frame = false;
  ImageEncoderOptions image{};
};

struct TokenDecoderImpl : torch::nn::Module {
  explicit TokenDecoderImpl(const TokenDecoderOptions& options);

  // Hidden states of a start position and of each given token: (B, 1 + given, width);
  // state i predicts token i.
  torch::Tensor states(const torch::Tensor& context, const torch::Tensor& tokens);
  torch::Tensor logits(const torch::Tensor& states) { return head->forward(states); }

  struct Decoded {
    torch::Tensor tokens;  // (B, positions), the end token after a row ends
    torch::Tensor hidden;  // (B, width): the state after the last token, the embedding
  };
  // Greedy decoding; where `end_token` is not negative, a row that has produced it gets
  // only end tokens after it, and decoding stops once every row has.
  Decoded greedy(const ObservationTensors& observations, int64_t end_token);

  TokenDecoderOptions options;
  ObservationEncoder encoder{nullptr};
  Trunk trunk{nullptr};
  torch::nn::Embedding token_embedding{nullptr};
  torch::Tensor start_token, token_positions;
  torch::nn::Linear head{nullptr};
};
TORCH_MODULE(TokenDecoder);

}  // namespace gambench::policy_core
