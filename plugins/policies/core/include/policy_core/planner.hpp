// Stage 2 of GAM, the planner (paper §3.2): observation tokens, then a
// start token and the schema codes, through a transformer that is causal over the
// codes. Code level l is predicted at the position before it (teacher forcing);
// h_intent is the hidden state at the last code, where the whole schema is known.
// From h_intent the Modulation head predicts z_pose (10) and the Dynamics head z_time.
#pragma once

#include <torch/torch.h>

#include "policy_core/observation_encoder.hpp"

namespace gambench::policy_core {

struct PlannerOptions {
  int64_t width = 128;
  int64_t heads = 4;
  int64_t layers = 2;
  int64_t levels = 3;
  int64_t codebook_size = 1024;
  bool rgb = false;
  bool gripper_frame = false;  // the encoder's gripper-frame features only
  ImageEncoderOptions image{};  // rgb: the CNN and its pooling
};

struct PlannerOutput {
  torch::Tensor logits;    // (B, levels, K)
  torch::Tensor h_intent;  // (B, width)
  torch::Tensor z_pose;    // (B, 10), normalised
  torch::Tensor z_time;    // (B, 1), normalised
};

struct PlannerImpl : torch::nn::Module {
  explicit PlannerImpl(const PlannerOptions& options);

  // Teacher forcing: `codes` (B, levels) are the tokenizer's labels.
  PlannerOutput forward(const ObservationTensors& observations, const torch::Tensor& codes);
  // The same, from the encoder's tokens of the observations (encoder->forward), so a
  // training step that also needs a no-grad pass encodes its frames once.
  PlannerOutput forward_from_context(const torch::Tensor& context, const torch::Tensor& codes);
  // Greedy decoding of the codes, then the heads on the decoded schema.
  PlannerOutput plan(const ObservationTensors& observations);

  PlannerOptions options;
  ObservationEncoder encoder{nullptr};
  Trunk trunk{nullptr};
  torch::nn::Embedding code_embedding{nullptr};  // levels * K rows: level l's code c is row l*K + c
  torch::Tensor start_token, code_positions;
  torch::nn::ModuleList code_heads{nullptr};
  torch::nn::Sequential modulation{nullptr}, dynamics{nullptr};

 private:
  // Hidden states of the schema positions: (B, 1 + given, width).
  torch::Tensor schema_states(const torch::Tensor& context, const torch::Tensor& codes);
  PlannerOutput heads(const torch::Tensor& states);
};
TORCH_MODULE(Planner);

}  // namespace gambench::policy_core
