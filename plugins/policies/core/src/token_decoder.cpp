#include "policy_core/token_decoder.hpp"

namespace gambench::policy_core {

TokenDecoderImpl::TokenDecoderImpl(const TokenDecoderOptions& o) : options(o) {
  encoder = register_module("encoder", ObservationEncoder(o.width, o.rgb, o.gripper_frame, o.image));
  trunk = register_module("trunk", Trunk(o.width, o.heads, o.layers));
  token_embedding = register_module("token_embedding", torch::nn::Embedding(o.vocabulary, o.width));
  start_token = register_parameter("start_token", 0.02 * torch::randn({1, 1, o.width}));
  token_positions = register_parameter("token_positions", 0.02 * torch::randn({o.positions + 1, o.width}));
  head = register_module("head", torch::nn::Linear(o.width, o.vocabulary));
}

torch::Tensor TokenDecoderImpl::states(const torch::Tensor& context, const torch::Tensor& tokens) {
  const int64_t batch = context.size(0), given = tokens.size(1);
  std::vector<torch::Tensor> parts{context, start_token.expand({batch, 1, options.width})};
  if (given > 0) parts.push_back(token_embedding->forward(tokens));
  auto sequence = torch::cat(parts, 1);
  const int64_t prefix = context.size(1), length = sequence.size(1);
  sequence = sequence + torch::cat({torch::zeros({prefix, options.width}), token_positions.narrow(0, 0, 1 + given)}, 0);
  return trunk->forward(sequence, prefix_causal_mask(prefix, length)).narrow(1, prefix, 1 + given);
}

TokenDecoderImpl::Decoded TokenDecoderImpl::greedy(const ObservationTensors& observations, int64_t end_token) {
  const auto context = encoder->forward(observations);
  const int64_t batch = context.size(0);
  auto tokens = torch::zeros({batch, 0}, torch::kLong);
  auto ended = torch::zeros({batch, 1}, torch::kBool);
  torch::Tensor last;
  for (int64_t position = 0; position < options.positions; ++position) {
    last = states(context, tokens).select(1, position);
    auto next = head->forward(last).argmax(1, true);
    if (end_token >= 0) {
      next = next.masked_fill(ended, end_token);
      ended = ended.logical_or(next.eq(end_token));
    }
    tokens = torch::cat({tokens, next}, 1);
    if (end_token >= 0 && ended.all().item<bool>()) break;
  }
  if (tokens.size(1) < options.positions) {
    tokens = torch::cat({tokens, torch::full({batch, options.positions - tokens.size(1)}, end_token, torch::kLong)}, 1);
  }
  return {tokens, states(context, tokens).select(1, options.positions)};
}

}  // namespace gambench::policy_core
