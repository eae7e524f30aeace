#include "policy_core/planner.hpp"

namespace gambench::policy_core {
namespace {

torch::nn::Sequential head(int64_t width, int64_t out) {
  return torch::nn::Sequential(torch::nn::Linear(width, width), torch::nn::GELU(), torch::nn::Linear(width, out));
}

}  // namespace

PlannerImpl::PlannerImpl(const PlannerOptions& o) : options(o) {
  encoder = register_module("encoder", ObservationEncoder(o.width, o.rgb, o.gripper_frame, o.image));
  trunk = register_module("trunk", Trunk(o.width, o.heads, o.layers));
  code_embedding = register_module("code_embedding", torch::nn::Embedding(o.levels * o.codebook_size, o.width));
  start_token = register_parameter("start_token", 0.02 * torch::randn({1, 1, o.width}));
  code_positions = register_parameter("code_positions", 0.02 * torch::randn({o.levels + 1, o.width}));
  code_heads = register_module("code_heads", torch::nn::ModuleList());
  for (int64_t level = 0; level < o.levels; ++level) code_heads->push_back(torch::nn::Linear(o.width, o.codebook_size));
  modulation = register_module("modulation", head(o.width, 10));
  dynamics = register_module("dynamics", head(o.width, 1));
}

torch::Tensor PlannerImpl::schema_states(const torch::Tensor& context, const torch::Tensor& codes) {
  const int64_t batch = context.size(0), given = codes.size(1);
  std::vector<torch::Tensor> parts{context, start_token.expand({batch, 1, options.width})};
  if (given > 0) {
    const auto offsets = torch::arange(given, torch::kLong).unsqueeze(0) * options.codebook_size;
    parts.push_back(code_embedding->forward(codes + offsets));
  }
  auto sequence = torch::cat(parts, 1);
  const int64_t prefix = context.size(1), length = sequence.size(1);
  sequence = sequence + torch::cat({torch::zeros({prefix, options.width}), code_positions.narrow(0, 0, 1 + given)}, 0);
  const auto hidden = trunk->forward(sequence, prefix_causal_mask(prefix, length));
  return hidden.narrow(1, prefix, 1 + given);
}

PlannerOutput PlannerImpl::heads(const torch::Tensor& states) {
  PlannerOutput out;
  std::vector<torch::Tensor> logits;
  for (int64_t level = 0; level < options.levels; ++level) {
    logits.push_back(code_heads[level]->as<torch::nn::Linear>()->forward(states.select(1, level)));
  }
  out.logits = torch::stack(logits, 1);
  out.h_intent = states.select(1, options.levels);
  out.z_pose = modulation->forward(out.h_intent);
  out.z_time = dynamics->forward(out.h_intent);
  return out;
}

PlannerOutput PlannerImpl::forward(const ObservationTensors& observations, const torch::Tensor& codes) {
  return forward_from_context(encoder->forward(observations), codes);
}

PlannerOutput PlannerImpl::forward_from_context(const torch::Tensor& context, const torch::Tensor& codes) {
  return heads(schema_states(context, codes));
}

PlannerOutput PlannerImpl::plan(const ObservationTensors& observations) {
  const auto context = encoder->forward(observations);
  auto codes = torch::zeros({context.size(0), 0}, torch::kLong);
  for (int64_t level = 0; level < options.levels; ++level) {
    const auto states = schema_states(context, codes);
    const auto logits = code_heads[level]->as<torch::nn::Linear>()->forward(states.select(1, level));
    codes = torch::cat({codes, logits.argmax(1, true)}, 1);
  }
  return heads(schema_states(context, codes));
}

}  // namespace gambench::policy_core
