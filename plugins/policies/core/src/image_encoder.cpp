#include "policy_core/image_encoder.hpp"

namespace gambench::policy_core {
namespace {

constexpr int64_t kImageGrid = 4;  // grid pooling: kImageGrid^2 tokens

void add_convolution(torch::nn::Sequential& cnn, int64_t in, int64_t out, int64_t kernel, bool group_norm) {
  cnn->push_back(torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, kernel).stride(2).padding(kernel / 2)));
  if (group_norm) cnn->push_back(torch::nn::GroupNorm(torch::nn::GroupNormOptions(kImageNormGroups, out)));
  cnn->push_back(torch::nn::ReLU());
}

}  // namespace

torch::Tensor spatial_soft_argmax(const torch::Tensor& features, const torch::Tensor& temperature) {
  TORCH_CHECK(features.dim() == 4, "spatial_soft_argmax takes (B, K, H, W) feature maps");
  const int64_t batch = features.size(0), maps = features.size(1), height = features.size(2), width = features.size(3);
  const auto weights = torch::softmax(features.reshape({batch, maps, height * width}) / temperature, 2)
                           .reshape({batch, maps, height, width});
  const auto xs = torch::linspace(-1.0, 1.0, width, features.options());
  const auto ys = torch::linspace(-1.0, 1.0, height, features.options());
  const auto x = (weights.sum(2) * xs).sum(2);  // marginal over rows, then the mean column
  const auto y = (weights.sum(3) * ys).sum(2);
  return torch::stack({x, y}, 2);
}

ImageEncoderImpl::ImageEncoderImpl(int64_t width, const ImageEncoderOptions& o) : options(o) {
  TORCH_CHECK(!o.group_norm || o.channels % kImageNormGroups == 0, "GroupNorm needs channels in multiples of ", kImageNormGroups);
  TORCH_CHECK(o.frame_history == 1 || o.frame_history == 2, "frame history is 1 or 2 frames, not ", o.frame_history);
  const int64_t c = o.channels, frames = o.frame_history;
  cnn = torch::nn::Sequential();
  add_convolution(cnn, 3, c, 5, o.group_norm);
  add_convolution(cnn, c, 2 * c, 3, o.group_norm);
  add_convolution(cnn, 2 * c, 2 * c, 3, o.group_norm);
  if (o.pooling == ImagePooling::grid) {
    add_convolution(cnn, 2 * c, 4 * c, 3, o.group_norm);
    cnn->push_back(torch::nn::AdaptiveAvgPool2d(torch::nn::AdaptiveAvgPool2dOptions(kImageGrid)));
    projection = register_module("projection", torch::nn::Linear(frames * 4 * c, width));
  } else {
    // Keypoints are read off the stride-8 maps (12x12 for a 96-pixel frame): finer
    // positions than the grid's last, stride-16 layer.
    keypoint_maps = register_module("keypoint_maps", torch::nn::Conv2d(torch::nn::Conv2dOptions(2 * c, o.keypoints, 1)));
    projection = register_module("projection", torch::nn::Linear(frames * 2, width));
    log_temperature = register_parameter("log_temperature", torch::zeros({1}));
  }
  register_module("cnn", cnn);
  positions = register_parameter("positions", 0.02 * torch::randn({tokens(), width}));
}

int64_t ImageEncoderImpl::tokens() const {
  return options.pooling == ImagePooling::grid ? kImageGrid * kImageGrid : options.keypoints;
}

torch::Tensor ImageEncoderImpl::forward(const torch::Tensor& pixels, const torch::Tensor& previous) {
  const bool two_frames = options.frame_history == 2;
  TORCH_CHECK(previous.defined() == two_frames, "an encoder of ", options.frame_history, " frame(s) given ",
              previous.defined() ? 2 : 1);
  // One CNN pass over both frames: GroupNorm works per sample, so stacking them changes nothing.
  const auto features = cnn->forward(two_frames ? torch::cat({pixels, previous}, 0) : pixels);
  auto per_token = options.pooling == ImagePooling::grid
                       ? features.flatten(2).transpose(1, 2)                                     // (F*B, 16, 4c)
                       : spatial_soft_argmax(keypoint_maps->forward(features), log_temperature.exp());  // (F*B, K, 2)
  if (two_frames) {
    const int64_t batch = pixels.size(0);
    per_token = torch::cat({per_token.narrow(0, 0, batch), per_token.narrow(0, batch, batch)}, 2);
  }
  return projection->forward(per_token) + positions;  // (B, tokens(), width)
}

}  // namespace gambench::policy_core
