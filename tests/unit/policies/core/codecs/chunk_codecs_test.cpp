// BEAST's and the bins' chunk codecs: round trips within their quantisation, and every
// well-formed token sequence decodes.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>

#include "action_codecs/beast_codec.hpp"
#include "action_codecs/bins_codec.hpp"

namespace gambench::action_codecs {
namespace {

constexpr Eigen::Index kLength = 16, kDims = 7, kGripper = 6;

// Smooth arm dimensions and a gripper that closes once, at a random step.
std::vector<Eigen::MatrixXd> chunks_with_a_gripper(int count, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::uniform_int_distribution<int> close_at(0, kLength);
  std::vector<Eigen::MatrixXd> chunks;
  for (int c = 0; c < count; ++c) {
    Eigen::MatrixXd chunk(kLength, kDims);
    const double a = uniform(random), b = uniform(random);
    const int closes = close_at(random);
    for (Eigen::Index t = 0; t < kLength; ++t) {
      const double s = static_cast<double>(t) / (kLength - 1);
      for (Eigen::Index d = 0; d < kGripper; ++d) chunk(t, d) = 0.1 * (a + b * s * s + 0.1 * static_cast<double>(d));
      chunk(t, kGripper) = t < closes ? 1.0 : 0.0;
    }
    chunks.push_back(chunk);
  }
  return chunks;
}

TEST(BeastCodec, RoundTripsSmoothDimensionsWithinTheFitAndTheBins) {
  const BeastOptions options{.gripper_dimension = static_cast<int>(kGripper)};
  const auto training = chunks_with_a_gripper(50, 1);
  const BeastCodec codec = BeastCodec::fit(training, options);
  EXPECT_EQ(codec.tokens_per_chunk(), 10 * kDims);
  for (const auto& chunk : chunks_with_a_gripper(10, 2)) {
    const auto decoded = codec.decode(codec.encode(chunk));
    ASSERT_TRUE(decoded.has_value());
    // A quadratic lies in the spline space: what is left is half a bin per control
    // point, and the basis sums to one.
    for (Eigen::Index d = 0; d < kGripper; ++d) {
      EXPECT_LE((decoded->col(d) - chunk.col(d)).cwiseAbs().maxCoeff(),
                codec.quantizer().bin_width(static_cast<std::size_t>(d)) / 2 + 1e-6)
          << d;
    }
    EXPECT_GE(decoded->col(kGripper).minCoeff(), -0.01);  // zero order: no overshoot past the levels
    EXPECT_LE(decoded->col(kGripper).maxCoeff(), 1.01);
  }
}

TEST(BeastCodec, EveryTokenSequenceOfTheRightLengthDecodes) {
  const BeastCodec codec = BeastCodec::fit(chunks_with_a_gripper(20, 3), BeastOptions{.gripper_dimension = 6});
  std::mt19937 random(5);
  std::uniform_int_distribution<int> token(0, 255);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<int> tokens(static_cast<std::size_t>(codec.tokens_per_chunk()));
    for (auto& t : tokens) t = token(random);
    const auto decoded = codec.decode(tokens);
    ASSERT_TRUE(decoded.has_value());
    EXPECT_TRUE(decoded->allFinite());
  }
  EXPECT_FALSE(codec.decode(std::vector<int>(69, 0)).has_value());
  EXPECT_FALSE(codec.decode(std::vector<int>(70, 256)).has_value());
  EXPECT_THROW(BeastCodec::fit(chunks_with_a_gripper(2, 3), BeastOptions{.gripper_dimension = 7}),
               std::invalid_argument);
}

// A dimension that does not move (a 6-D rotation entry that stays 0 up to float noise)
// gives BEAST the same tokens in every chunk.
TEST(BeastCodec, ADimensionThatDoesNotMoveHasTheSameTokensInEveryChunk) {
  constexpr Eigen::Index kStill = 2;
  std::mt19937 random(13);
  std::uniform_real_distribution<double> noise(-1e-7, 1e-7);
  auto chunks = chunks_with_a_gripper(40, 5);
  for (auto& chunk : chunks) {
    for (Eigen::Index t = 0; t < kLength; ++t) chunk(t, kStill) = noise(random);
  }
  const BeastCodec codec = BeastCodec::fit(chunks, BeastOptions{.gripper_dimension = static_cast<int>(kGripper)});
  std::map<std::size_t, std::set<int>> tokens_at;
  for (const auto& chunk : chunks) {
    const auto encoded = codec.encode(chunk);
    for (std::size_t i = kStill; i < encoded.size(); i += kDims) tokens_at[i].insert(encoded[i]);
  }
  ASSERT_EQ(tokens_at.size(), 10U);
  for (const auto& [position, tokens] : tokens_at) EXPECT_EQ(tokens.size(), 1U) << position;
}

TEST(BinsCodec, DecodesEachValueWithinHalfABinOfItself) {
  const auto training = chunks_with_a_gripper(50, 4);
  const BinsCodec codec = BinsCodec::fit(training, 256);
  EXPECT_EQ(codec.tokens_per_chunk(), kLength * kDims);
  const auto& chunk = training[7];
  const auto decoded = codec.decode(codec.encode(chunk));
  ASSERT_TRUE(decoded.has_value());
  for (Eigen::Index d = 0; d < kGripper; ++d) {
    const double half = codec.quantizer().bin_width(static_cast<std::size_t>(d)) / 2;
    for (Eigen::Index t = 0; t < kLength; ++t) {
      const double low = codec.quantizer().decode(0, static_cast<std::size_t>(d)) - half;
      const double high = codec.quantizer().decode(255, static_cast<std::size_t>(d)) + half;
      if (chunk(t, d) < low || chunk(t, d) > high) continue;  // beyond the 1st/99th percentile: the end bin
      EXPECT_LE(std::abs((*decoded)(t, d) - chunk(t, d)), half + 1e-12);
    }
  }
  EXPECT_FALSE(codec.decode(std::vector<int>(5, 0)).has_value());
  EXPECT_THROW(codec.encode(Eigen::MatrixXd::Zero(kLength - 1, kDims)), std::invalid_argument);
}

}  // namespace
}  // namespace gambench::action_codecs
