#include "action_codecs/fast_codec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace gambench::action_codecs {
namespace {

constexpr Eigen::Index kLength = 16, kDims = 7;

// Smooth chunks: a random offset, slope and slow wave per dimension.
std::vector<Eigen::MatrixXd> smooth_chunks(int count, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<Eigen::MatrixXd> chunks;
  for (int c = 0; c < count; ++c) {
    Eigen::MatrixXd chunk(kLength, kDims);
    for (Eigen::Index d = 0; d < kDims; ++d) {
      const double offset = uniform(random), slope = 0.5 * uniform(random), wave = 0.2 * uniform(random);
      for (Eigen::Index t = 0; t < kLength; ++t) {
        const double s = static_cast<double>(t) / (kLength - 1);
        chunk(t, d) = 0.1 * (offset + slope * s + wave * std::sin(std::numbers::pi * s));
      }
    }
    chunks.push_back(chunk);
  }
  return chunks;
}

const FastOptions kOptions{.scale = 10.0, .vocabulary = 256};

TEST(FastCodec, RoundingErrorStaysWithinItsBound) {
  const auto chunks = smooth_chunks(60, 1);
  const FastCodec codec = FastCodec::fit(chunks, kOptions);
  for (const auto& chunk : smooth_chunks(20, 2)) {
    const auto decoded = codec.decode(codec.encode(chunk));
    ASSERT_TRUE(decoded.has_value());
    const Eigen::MatrixXd unit_error = codec.normalized(*decoded) - codec.normalized(chunk);
    // Parseval: each coefficient is off by at most 0.5 / scale, so is the RMS over time.
    for (Eigen::Index d = 0; d < kDims; ++d) {
      EXPECT_LE(std::sqrt(unit_error.col(d).squaredNorm() / kLength), 0.5 / kOptions.scale + 1e-12) << d;
    }
  }
}

// A 6-D rotation entry of a grasp that only turns about the vertical is constant up to
// float noise; scaled between bounds of that noise it would fill every coefficient.
TEST(FastCodec, ADimensionThatDoesNotMoveHasOnlyZeroCoefficients) {
  constexpr Eigen::Index kStill = 3;
  std::mt19937 random(11);
  std::uniform_real_distribution<double> noise(-1e-8, 1e-8);
  auto chunks = smooth_chunks(60, 5);
  for (auto& chunk : chunks) {
    for (Eigen::Index t = 0; t < kLength; ++t) chunk(t, kStill) = 0.5 + noise(random);
  }
  const FastCodec codec = FastCodec::fit(chunks, kOptions);
  for (const auto& chunk : chunks) {
    const auto symbols = codec.coefficients(chunk);
    for (Eigen::Index k = 0; k < kLength; ++k) {
      ASSERT_EQ(symbols[static_cast<std::size_t>(k * kDims + kStill)], codec.coefficient_bound()) << k;
    }
    const auto decoded = codec.decode(codec.encode(chunk));
    ASSERT_TRUE(decoded.has_value());
    EXPECT_LT((decoded->col(kStill).array() - 0.5).abs().maxCoeff(), 1e-7);
  }
}

TEST(FastCodec, BytePairEncodingIsLosslessOnTheTrainingChunksAndCompresses) {
  const auto chunks = smooth_chunks(60, 3);
  const FastCodec codec = FastCodec::fit(chunks, kOptions);
  std::size_t tokens = 0;
  for (const auto& chunk : chunks) {
    const auto encoded = codec.encode(chunk);
    EXPECT_EQ(codec.bpe().decode(encoded), codec.coefficients(chunk));
    tokens += encoded.size();
  }
  EXPECT_LT(tokens, chunks.size() * kLength * kDims / 2);
  EXPECT_LE(codec.bpe().vocabulary(), kOptions.vocabulary);
}

TEST(FastCodec, CoefficientsStayWithinTheAlphabet) {
  const FastCodec codec = FastCodec::fit(smooth_chunks(10, 4), kOptions);
  const Eigen::MatrixXd extreme = Eigen::MatrixXd::Constant(kLength, kDims, 100.0);  // clipped to +1
  for (const int symbol : codec.coefficients(extreme)) {
    EXPECT_GE(symbol, 0);
    EXPECT_LE(symbol, 2 * codec.coefficient_bound());
  }
}

TEST(FastCodec, InvalidSequencesDecodeToNothingAndNeverToNaN) {
  const FastCodec codec = FastCodec::fit(smooth_chunks(40, 5), kOptions);
  std::mt19937 random(9);
  std::uniform_int_distribution<int> token(-2, codec.bpe().vocabulary() + 2), length(0, 60);
  int invalid = 0;
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<int> tokens(static_cast<std::size_t>(length(random)));
    for (auto& t : tokens) t = token(random);
    const auto decoded = codec.decode(tokens);
    if (!decoded) {
      ++invalid;
    } else {
      EXPECT_TRUE(decoded->allFinite());
    }
  }
  EXPECT_GT(invalid, 0);
  EXPECT_FALSE(codec.decode({}).has_value());
}

// A sequence with too few or too many coefficients, cut or padded with zeros: the
// chunk of its first length x dimensions coefficients, the missing ones zero.
TEST(FastCodec, CutOrPaddedDecodeKeepsTheCoefficientsItHas) {
  const FastCodec codec = FastCodec::fit(smooth_chunks(40, 7), kOptions);
  const auto chunk = smooth_chunks(1, 8).front();
  const auto symbols = codec.coefficients(chunk);
  const std::size_t full = symbols.size(), half = full / 2;
  std::vector<int> padded(symbols.begin(), symbols.begin() + static_cast<std::ptrdiff_t>(half));
  padded.resize(full, codec.coefficient_bound());
  const auto from_half = codec.decode_cut_or_padded(codec.bpe().encode({symbols.begin(), symbols.begin() + static_cast<std::ptrdiff_t>(half)}));
  ASSERT_TRUE(from_half.has_value());
  EXPECT_LT((*from_half - codec.from_coefficients(padded)).cwiseAbs().maxCoeff(), 1e-12);
  std::vector<int> longer = symbols;
  longer.insert(longer.end(), {0, 1, 2});
  EXPECT_FALSE(codec.decode(codec.bpe().encode(longer)).has_value());
  const auto cut = codec.decode_cut_or_padded(codec.bpe().encode(longer));
  ASSERT_TRUE(cut.has_value());
  EXPECT_LT((*cut - codec.from_coefficients(symbols)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_FALSE(codec.decode_cut_or_padded({codec.bpe().vocabulary()}).has_value());
}

TEST(FastCodec, RefusesChunksOfAnotherShapeOrWithNaN) {
  const FastCodec codec = FastCodec::fit(smooth_chunks(10, 6), kOptions);
  EXPECT_THROW(codec.encode(Eigen::MatrixXd::Zero(kLength, kDims - 1)), std::invalid_argument);
  Eigen::MatrixXd chunk = Eigen::MatrixXd::Zero(kLength, kDims);
  chunk(3, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(codec.encode(chunk), std::invalid_argument);
  EXPECT_THROW(FastCodec::fit({}, kOptions), std::invalid_argument);
  EXPECT_THROW(FastCodec::fit(smooth_chunks(2, 6), FastOptions{.scale = 10.0, .vocabulary = 8}), std::invalid_argument);
}

}  // namespace
}  // namespace gambench::action_codecs
