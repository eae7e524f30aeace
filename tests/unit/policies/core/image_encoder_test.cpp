#include <gtest/gtest.h>

#include "policy_core/image_encoder.hpp"

namespace gambench::policy_core {
namespace {

TEST(SpatialSoftArgmax, ASharpPeakGivesItsOwnPixelCentreWithXAlongTheWidth) {
  const int64_t height = 7, width = 11;
  for (const auto& [row, column] : std::vector<std::pair<int64_t, int64_t>>{{0, 0}, {3, 8}, {6, 10}, {2, 5}}) {
    auto maps = torch::zeros({1, 1, height, width});
    maps[0][0][row][column] = 1.0;
    const auto point = spatial_soft_argmax(maps, torch::full({1}, 0.01));
    EXPECT_NEAR(point[0][0][0].item<double>(), -1.0 + 2.0 * column / (width - 1), 1e-4);
    EXPECT_NEAR(point[0][0][1].item<double>(), -1.0 + 2.0 * row / (height - 1), 1e-4);
  }
}

TEST(SpatialSoftArgmax, AFlatMapGivesTheCentreAndEachMapIsReadOnItsOwn) {
  auto maps = torch::zeros({2, 3, 5, 5});
  maps[1][2][4][0] = 50.0;  // only the third map of the second frame has a peak
  const auto points = spatial_soft_argmax(maps, torch::ones({1}));
  for (int64_t b = 0; b < 2; ++b) {
    for (int64_t k = 0; k < 3; ++k) {
      if (b == 1 && k == 2) continue;
      EXPECT_NEAR(points[b][k][0].item<double>(), 0.0, 1e-6);
      EXPECT_NEAR(points[b][k][1].item<double>(), 0.0, 1e-6);
    }
  }
  EXPECT_NEAR(points[1][2][0].item<double>(), -1.0, 1e-4);
  EXPECT_NEAR(points[1][2][1].item<double>(), 1.0, 1e-4);
}

TEST(SpatialSoftArgmax, GradientsReachTheMapsAndTheTemperature) {
  auto maps = torch::randn({2, 4, 6, 6}).requires_grad_(true);
  auto temperature = torch::full({1}, 0.7).requires_grad_(true);
  spatial_soft_argmax(maps, temperature).pow(2).sum().backward();
  EXPECT_TRUE(maps.grad().isfinite().all().item<bool>());
  EXPECT_GT(maps.grad().abs().sum().item<double>(), 0.0);
  EXPECT_GT(temperature.grad().abs().item<double>(), 0.0);
}

TEST(ImageEncoder, GridGivesSixteenTokensAndKeypointsOnePerKeypoint) {
  torch::manual_seed(0);
  const auto pixels = torch::rand({3, 3, 32, 32}) - 0.5;
  ImageEncoder grid(24, ImageEncoderOptions{});
  EXPECT_EQ(grid->tokens(), 16);
  EXPECT_EQ(grid->forward(pixels).sizes(), (std::vector<int64_t>{3, 16, 24}));
  ImageEncoder keypoints(24, ImageEncoderOptions{.pooling = ImagePooling::keypoints, .group_norm = false, .keypoints = 5});
  EXPECT_EQ(keypoints->tokens(), 5);
  EXPECT_EQ(keypoints->forward(pixels).sizes(), (std::vector<int64_t>{3, 5, 24}));
}

TEST(ImageEncoder, ChannelsSetTheWidthOfEveryConvolutionAndNotTheTokens) {
  torch::manual_seed(2);
  const auto pixels = torch::rand({2, 3, 32, 32}) - 0.5;
  for (const ImagePooling pooling : {ImagePooling::grid, ImagePooling::keypoints}) {
    ImageEncoder narrow(24, ImageEncoderOptions{.pooling = pooling, .group_norm = true, .keypoints = 6, .channels = 8});
    ImageEncoder wide(24, ImageEncoderOptions{.pooling = pooling, .group_norm = true, .keypoints = 6, .channels = 16});
    EXPECT_EQ(narrow->forward(pixels).sizes(), wide->forward(pixels).sizes());
    std::vector<int64_t> narrow_out, wide_out;
    for (const auto& p : narrow->cnn->parameters()) {
      if (p.dim() == 4) narrow_out.push_back(p.size(0));
    }
    for (const auto& p : wide->cnn->parameters()) {
      if (p.dim() == 4) wide_out.push_back(p.size(0));
    }
    ASSERT_EQ(narrow_out.size(), wide_out.size());
    EXPECT_EQ(narrow_out.front(), 8);
    for (std::size_t i = 0; i < narrow_out.size(); ++i) EXPECT_EQ(2 * narrow_out[i], wide_out[i]);
  }
}

TEST(ImageEncoder, WithGroupNormAFramesTokensDoNotDependOnTheRestOfTheBatch) {
  torch::manual_seed(1);
  const auto pixels = torch::rand({4, 3, 32, 32}) - 0.5;
  for (const ImagePooling pooling : {ImagePooling::grid, ImagePooling::keypoints}) {
    ImageEncoder encoder(16, ImageEncoderOptions{.pooling = pooling, .group_norm = true, .keypoints = 6});
    const auto batch = encoder->forward(pixels);
    const auto alone = encoder->forward(pixels.narrow(0, 2, 1));
    EXPECT_TRUE(torch::allclose(batch.narrow(0, 2, 1), alone, 1e-5, 1e-6));
  }
}

TEST(ImageEncoder, TwoFramesKeepTheTokensOfOneAndEachTokenReadsBoth) {
  torch::manual_seed(3);
  const auto pixels = torch::rand({2, 3, 32, 32}) - 0.5, earlier = torch::rand({2, 3, 32, 32}) - 0.5;
  for (const ImagePooling pooling : {ImagePooling::grid, ImagePooling::keypoints}) {
    ImageEncoder one(24, ImageEncoderOptions{.pooling = pooling, .group_norm = true, .keypoints = 6, .channels = 8});
    ImageEncoder two(24, ImageEncoderOptions{
                             .pooling = pooling, .group_norm = true, .keypoints = 6, .channels = 8, .frame_history = 2});
    const auto tokens = two->forward(pixels, earlier);
    EXPECT_EQ(tokens.sizes(), one->forward(pixels).sizes());
    // The previous frame changes the tokens, and a sample's tokens read only its own frames.
    EXPECT_FALSE(torch::allclose(tokens, two->forward(pixels, pixels)));
    EXPECT_TRUE(torch::allclose(tokens.narrow(0, 1, 1), two->forward(pixels.narrow(0, 1, 1), earlier.narrow(0, 1, 1)),
                                1e-5, 1e-6));
    // Swapping the frames is not the same picture: the two halves of a token are told apart.
    EXPECT_FALSE(torch::allclose(tokens, two->forward(earlier, pixels)));
    EXPECT_THROW(two->forward(pixels), c10::Error);
    EXPECT_THROW(one->forward(pixels, earlier), c10::Error);
  }
}

}  // namespace
}  // namespace gambench::policy_core
