// The CNN that turns a camera frame into image tokens for the observation encoder.
// Two ways of pooling its feature maps: a 4x4 grid of averaged features (what each
// region looks like), or spatial-softmax keypoints (where each learned feature is: the
// expected image position of a softmax over one feature map), which keeps the object
// positions a manipulation policy needs. GroupNorm between the convolutions is an
// option; it does not depend on the batch, so training and inference agree. With a
// history of two frames, both go through the same CNN and each token carries the
// feature (or keypoint) of both side by side: where a thing is and where it was, at the
// token count of one frame.
#pragma once

#include <torch/torch.h>

namespace gambench::policy_core {

enum class ImagePooling { grid, keypoints };

// GroupNorm's groups: with encoder.image_norm=group the channels are a multiple of it.
constexpr int64_t kImageNormGroups = 8;

struct ImageEncoderOptions {
  ImagePooling pooling = ImagePooling::grid;
  bool group_norm = false;
  int64_t keypoints = 32;  // with ImagePooling::keypoints: tokens, one per keypoint
  int64_t channels = 32;   // the first convolution's; the next ones have twice as many
  bool wrist_camera = false;  // also the gripper camera's frame, through a CNN of its own
  int64_t frame_history = 1;  // frames per camera: the current one, or also the previous one (2)
};

// features (B, K, H, W) -> (B, K, 2): each map's expected (x, y) under a softmax over
// its H*W positions at `temperature`, x along the width, both in [-1, 1] (pixel
// centres from -1 to 1).
torch::Tensor spatial_soft_argmax(const torch::Tensor& features, const torch::Tensor& temperature);

struct ImageEncoderImpl : torch::nn::Module {
  ImageEncoderImpl(int64_t width, const ImageEncoderOptions& options);
  // pixels (B, 3, H, W) in [-0.5, 0.5] -> (B, tokens(), width), before kind embeddings.
  // `previous` holds the earlier frames, of the same shape, exactly when
  // options.frame_history is 2.
  torch::Tensor forward(const torch::Tensor& pixels, const torch::Tensor& previous = {});
  int64_t tokens() const;

  ImageEncoderOptions options;
  torch::nn::Sequential cnn{nullptr};
  torch::nn::Conv2d keypoint_maps{nullptr};
  torch::nn::Linear projection{nullptr};
  torch::Tensor positions;        // one embedding per grid cell or keypoint
  torch::Tensor log_temperature;  // keypoints: the softmax's learnt sharpness
};
TORCH_MODULE(ImageEncoder);

}  // namespace gambench::policy_core
