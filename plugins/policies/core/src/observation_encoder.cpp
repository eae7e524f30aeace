#include "policy_core/observation_encoder.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace gambench::policy_core {
namespace {

constexpr int64_t kMaxObjects = 8;
enum TokenKind : int64_t { kProprioToken = 0, kObjectToken = 1, kImageToken = 2, kWordToken = 3, kWristToken = 4 };

// (N, H, W, 3) uint8 frames as (N, 3, H, W) floats in [-0.5, 0.5]; undefined stays undefined.
torch::Tensor centred_pixels(const torch::Tensor& frames) {
  if (!frames.defined()) return {};
  return frames.permute({0, 3, 1, 2}).to(torch::kFloat32) / 255.0 - 0.5;
}

// The tokens of one camera, checking the frames the encoder was built for are there.
torch::Tensor camera_tokens(ImageEncoder& encoder, const torch::Tensor& frames, const torch::Tensor& previous,
                            const std::string& camera) {
  if (encoder->options.frame_history == 2 && !previous.defined()) {
    throw std::invalid_argument("policy trained on two frames per camera given no previous " + camera + " frame");
  }
  return encoder->forward(centred_pixels(frames), encoder->options.frame_history == 2 ? centred_pixels(previous)
                                                                                      : torch::Tensor());
}

// 1 for every feature, or only for the gripper-frame ones.
template <std::size_t N>
torch::Tensor feature_mask(int64_t dims, const std::array<int64_t, N>& gripper_frame_features, bool gripper_frame) {
  if (!gripper_frame) return torch::ones({dims});
  auto mask = torch::zeros({dims});
  for (int64_t i : gripper_frame_features) mask[i] = 1.0;
  return mask;
}

}  // namespace

ObservationEncoderImpl::ObservationEncoderImpl(int64_t width, bool rgb_mode, bool gripper_frame,
                                               const ImageEncoderOptions& image_options)
    : rgb(rgb_mode) {
  proprio_mask = feature_mask(kProprioDims, kProprioGripperFrameFeatures, gripper_frame);
  object_mask = feature_mask(kObjectDims, kObjectGripperFrameFeatures, gripper_frame);
  proprio = register_module("proprio", torch::nn::Linear(kProprioDims, width));
  words = register_module("words", torch::nn::Embedding(kInstructionVocabulary, width));
  kinds = register_module("kinds", torch::nn::Embedding(5, width));
  word_positions = register_parameter("word_positions", 0.02 * torch::randn({kInstructionTokens, width}));
  if (rgb) {
    image = register_module("image", ImageEncoder(width, image_options));
    if (image_options.wrist_camera) wrist_image = register_module("wrist_image", ImageEncoder(width, image_options));
  } else {
    object = register_module("object", torch::nn::Linear(kObjectDims, width));
    // Attention is blind to order: without a slot per object the policy could not
    // tell the object to move (first) from the one to move it to.
    object_slots = register_parameter("object_slots", 0.02 * torch::randn({kMaxObjects, width}));
  }
  proprio_mean = register_buffer("proprio_mean", torch::zeros({kProprioDims}));
  proprio_std = register_buffer("proprio_std", torch::ones({kProprioDims}));
  object_mean = register_buffer("object_mean", torch::zeros({kObjectDims}));
  object_std = register_buffer("object_std", torch::ones({kObjectDims}));
}

void ObservationEncoderImpl::fit_normalization(const ObservationTensors& observations) {
  torch::NoGradGuard no_grad;
  const Normalizer p = Normalizer::fit(observations.proprio, 1, kInputStdFloor);
  const Normalizer o = Normalizer::fit(observations.objects.reshape({-1, kObjectDims}), 1, kInputStdFloor);
  proprio_mean.copy_(p.mean);
  proprio_std.copy_(p.std);
  object_mean.copy_(o.mean);
  object_std.copy_(o.std);
}

void ObservationEncoderImpl::check_loaded_layout(const std::string& checkpoint) const {
  auto check = [&](const char* what, int64_t saved, int64_t built) {
    if (saved != built) {
      throw std::runtime_error(checkpoint + ": its " + what + " features are " + std::to_string(saved) +
                               "-D, this build's are " + std::to_string(built) +
                               "-D (saved by another gambench build; retrain)");
    }
  };
  check("proprio", proprio->weight.size(1), kProprioDims);
  check("proprio", proprio_mean.size(0), kProprioDims);
  if (!rgb) {
    check("object", object->weight.size(1), kObjectDims);
    check("object", object_mean.size(0), kObjectDims);
  }
}

int64_t ObservationEncoderImpl::observation_tokens() const {
  if (!rgb) throw std::logic_error("observation_tokens() counts the tokens of frames; this encoder reads states");
  return 1 + image->tokens() + (wrist_image ? wrist_image->tokens() : 0);
}

torch::Tensor ObservationEncoderImpl::forward(const ObservationTensors& observations) {
  const int64_t batch = observations.size();
  std::vector<torch::Tensor> tokens;
  tokens.push_back((proprio->forward(proprio_mask * (observations.proprio - proprio_mean) / proprio_std) +
                    kinds->weight[kProprioToken])
                       .unsqueeze(1));
  if (rgb) {
    if (!observations.images.defined()) throw std::invalid_argument("rgb policy given an observation without a frame");
    tokens.push_back(camera_tokens(image, observations.images, observations.previous_images, "scene camera") +
                     kinds->weight[kImageToken]);
    if (wrist_image) {
      if (!observations.wrist_images.defined()) {
        throw std::invalid_argument("policy trained with the wrist camera given an observation without its frame");
      }
      tokens.push_back(camera_tokens(wrist_image, observations.wrist_images, observations.previous_wrist_images,
                                     "wrist camera") +
                       kinds->weight[kWristToken]);
    }
  } else {
    const int64_t objects = observations.objects.size(1);
    if (objects > kMaxObjects) {
      throw std::invalid_argument("observations have " + std::to_string(objects) + " objects; the encoder takes at most " +
                                  std::to_string(kMaxObjects));
    }
    tokens.push_back(object->forward(object_mask * (observations.objects - object_mean) / object_std) +
                     object_slots.narrow(0, 0, objects) + kinds->weight[kObjectToken]);
  }
  tokens.push_back(words->forward(observations.instruction) + word_positions + kinds->weight[kWordToken]);
  auto out = torch::cat(tokens, 1);
  TORCH_CHECK(out.size(0) == batch, "encoder batch mismatch");
  return out;
}

TrunkImpl::TrunkImpl(int64_t width, int64_t heads, int64_t layers) {
  auto layer = torch::nn::TransformerEncoderLayerOptions(width, heads).dim_feedforward(2 * width).dropout(0.0);
  encoder = register_module("encoder", torch::nn::TransformerEncoder(torch::nn::TransformerEncoderOptions(layer, layers)));
}

torch::Tensor TrunkImpl::forward(const torch::Tensor& x, const torch::Tensor& mask) {
  // libtorch 1.13's transformer layers are sequence-first.
  const auto y = mask.defined() ? encoder->forward(x.transpose(0, 1), mask) : encoder->forward(x.transpose(0, 1));
  return y.transpose(0, 1);
}

torch::Tensor prefix_causal_mask(int64_t prefix, int64_t length) {
  auto mask = torch::zeros({length, length});
  auto m = mask.accessor<float, 2>();
  const float blocked = -std::numeric_limits<float>::infinity();
  for (int64_t i = 0; i < length; ++i) {
    for (int64_t j = std::max(prefix, i + 1); j < length; ++j) m[i][j] = blocked;
  }
  return mask;
}

}  // namespace gambench::policy_core
