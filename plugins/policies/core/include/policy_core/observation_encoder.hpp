// The observation encoder shared by GAM's planner and the regression baseline: each
// observation becomes a sequence of width-D tokens, one for proprioception, one per
// object (state mode, each with its own slot embedding) or the image tokens of the
// frame (rgb mode: a grid of CNN features or keypoints, see image_encoder.hpp), and one
// per instruction word. Input normalisation lives in buffers, so it is saved with the
// weights. With gripper_frame, only the features that do not change when the whole
// scene moves or turns about the vertical reach the model: heights, the gripper's
// opening, and each object's offset and yaw in the gripper's heading frame.
#pragma once

#include <torch/torch.h>

#include "policy_core/image_encoder.hpp"
#include "policy_core/samples.hpp"

namespace gambench::policy_core {

struct ObservationEncoderImpl : torch::nn::Module {
  ObservationEncoderImpl(int64_t width, bool rgb, bool gripper_frame = false, const ImageEncoderOptions& image = {});

  // Statistics of proprio and object features from the training observations.
  void fit_normalization(const ObservationTensors& observations);
  torch::Tensor forward(const ObservationTensors& observations);  // (B, S, width)
  // In rgb mode, the tokens of the observed scene that open forward()'s sequence,
  // before the instruction's: proprio, then the cameras' image tokens.
  int64_t observation_tokens() const;
  // After loading weights: libtorch's archive silently resizes parameters and buffers
  // to the saved ones, so a checkpoint of a build with other feature sizes would load
  // and then fail every act(). Throws naming `checkpoint` and both sizes.
  void check_loaded_layout(const std::string& checkpoint) const;

  bool rgb;
  // 1 for every feature the model sees, 0 for the world-frame ones gripper_frame hides.
  // Derived from the config, not saved: the weights keep one layout in both frames.
  torch::Tensor proprio_mask, object_mask;
  torch::nn::Linear proprio{nullptr}, object{nullptr};
  ImageEncoder image{nullptr}, wrist_image{nullptr};
  torch::nn::Embedding words{nullptr}, kinds{nullptr};
  torch::Tensor word_positions, object_slots;
  torch::Tensor proprio_mean, proprio_std, object_mean, object_std;
};
TORCH_MODULE(ObservationEncoder);

// A stack of transformer encoder layers on batch-first sequences.
struct TrunkImpl : torch::nn::Module {
  TrunkImpl(int64_t width, int64_t heads, int64_t layers);
  // x (B, S, width); mask (S, S) additive (0 or -inf), or undefined for full attention.
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& mask = {});
  torch::nn::TransformerEncoder encoder{nullptr};
};
TORCH_MODULE(Trunk);

// Positions [0, prefix) attend to each other; every later position attends to the
// prefix and to the later positions up to itself (causal decoding after a context).
torch::Tensor prefix_causal_mask(int64_t prefix, int64_t length);

}  // namespace gambench::policy_core
