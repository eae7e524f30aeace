#include "action_codecs/uniform_quantizer.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "../../../../support/expect_throws_message.hpp"

namespace gambench::action_codecs {
namespace {

TEST(Quantile, InterpolatesBetweenOrderStatistics) {
  EXPECT_DOUBLE_EQ(quantile({3, 1, 2, 4}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile({3, 1, 2, 4}, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(quantile({3, 1, 2, 4}, 0.5), 2.5);
  EXPECT_THROW(quantile({}, 0.5), std::invalid_argument);
  EXPECT_THROW(quantile({1.0}, 1.5), std::invalid_argument);
}

TEST(UniformQuantizer, EachBinCentreDecodesWithinHalfABin) {
  const UniformQuantizer bins({-1.0, 0.0}, {1.0, 0.3}, 256);
  for (std::size_t d = 0; d < 2; ++d) {
    const double low = d == 0 ? -1.0 : 0.0, high = d == 0 ? 1.0 : 0.3;
    for (int i = 0; i <= 1000; ++i) {
      const double value = low + (high - low) * i / 1000.0;
      EXPECT_LE(std::abs(bins.decode(bins.encode(value, d), d) - value), bins.bin_width(d) / 2 + 1e-12) << value;
    }
    for (int bin = 0; bin < 256; ++bin) EXPECT_EQ(bins.encode(bins.decode(bin, d), d), bin);
  }
}

TEST(UniformQuantizer, ValuesOutsideTheBoundsTakeTheEndBins) {
  const UniformQuantizer bins({0.0}, {1.0}, 256);
  EXPECT_EQ(bins.encode(-5.0, 0), 0);
  EXPECT_EQ(bins.encode(1.0, 0), 255);
  EXPECT_EQ(bins.encode(7.0, 0), 255);
}

TEST(UniformQuantizer, FitsTheQuantilesOfEachColumn) {
  Eigen::MatrixXd samples(101, 1);
  for (int i = 0; i <= 100; ++i) samples(i, 0) = i;
  const auto bins = UniformQuantizer::fit_quantiles(samples, 0.01, 0.99, 98);
  EXPECT_DOUBLE_EQ(bins.bin_width(0), 1.0);
  EXPECT_DOUBLE_EQ(bins.decode(0, 0), 1.5);
}

// A dimension that does not move, fitted: its float noise must land in one bin, not
// spread over all of them, and a dimension that moves keeps its quantiles.
TEST(UniformQuantizer, FittedBoundsHoldADimensionThatDoesNotMoveInOneBin) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> noise(-1e-7, 1e-7);
  Eigen::MatrixXd samples(200, 2);
  for (int i = 0; i < 200; ++i) {
    samples(i, 0) = 1.0 + noise(random);
    samples(i, 1) = i / 199.0;
  }
  for (const int count : {256, 5}) {
    const auto bins = UniformQuantizer::fit_quantiles(samples, 0.01, 0.99, count);
    EXPECT_NEAR(bins.high()[0] - bins.low()[0], kMinimumFittedSpan, 1e-12);
    for (int i = 0; i < 200; ++i) EXPECT_EQ(bins.encode(samples(i, 0), 0), count / 2) << count << " " << i;
    EXPECT_NEAR(bins.decode(count / 2, 0), 1.0, 1e-7);
    EXPECT_DOUBLE_EQ(bins.low()[1], 0.01);
    EXPECT_DOUBLE_EQ(bins.high()[1], 0.99);
  }
  // The constructor keeps the bounds it is given: a checkpoint's are restored exactly.
  EXPECT_DOUBLE_EQ(UniformQuantizer({1.0}, {1.0 + 1e-7}, 8).high()[0], 1.0 + 1e-7);
  GAMBENCH_EXPECT_THROWS_MESSAGE(UniformQuantizer::fitted({1.0}, {0.0}, 8), std::invalid_argument,
                                 ::testing::HasSubstr("dimension 0 has low > high"));
}

TEST(UniformQuantizer, RefusesBadBoundsBinsAndValues) {
  GAMBENCH_EXPECT_THROWS_MESSAGE(UniformQuantizer({1.0}, {0.0}, 8), std::invalid_argument,
                                 ::testing::HasSubstr("dimension 0 has low > high"));
  EXPECT_THROW(UniformQuantizer({0.0}, {1.0}, 0), std::invalid_argument);
  const UniformQuantizer bins({0.0}, {1.0}, 8);
  EXPECT_THROW(bins.decode(8, 0), std::out_of_range);
  EXPECT_THROW(bins.encode(std::numeric_limits<double>::quiet_NaN(), 0), std::invalid_argument);
}

}  // namespace
}  // namespace gambench::action_codecs
