#include "core/statistics.hpp"

#include <gtest/gtest.h>

namespace gambench::host {
namespace {

// The Wilson test vectors of the statistics rules, in percent to two decimals.
TEST(WilsonInterval, MatchesPublishedVectors) {
  struct Vector { int k, n; double low, high; };
  for (const Vector& v : {Vector{9, 10, 59.58, 98.21}, Vector{7, 10, 39.68, 89.22}, Vector{14, 20, 48.10, 85.45}}) {
    const Interval i = wilson_interval(v.k, v.n);
    EXPECT_NEAR(100.0 * i.low, v.low, 0.005) << v.k << "/" << v.n;
    EXPECT_NEAR(100.0 * i.high, v.high, 0.005) << v.k << "/" << v.n;
  }
}

TEST(WilsonInterval, StaysInsideUnitIntervalAndContainsTheRate) {
  for (int n = 1; n <= 80; n += 7) {
    for (int k = 0; k <= n; ++k) {
      const Interval i = wilson_interval(k, n);
      const double rate = static_cast<double>(k) / n;
      EXPECT_GE(i.low, 0.0);
      EXPECT_LE(i.high, 1.0);
      EXPECT_LE(i.low, rate + 1e-12);
      EXPECT_GE(i.high, rate - 1e-12);
    }
  }
}

TEST(WilsonInterval, IsSymmetricUnderSwappingSuccessAndFailure) {
  const Interval a = wilson_interval(3, 17);
  const Interval b = wilson_interval(14, 17);
  EXPECT_NEAR(a.low, 1.0 - b.high, 1e-12);
  EXPECT_NEAR(a.high, 1.0 - b.low, 1e-12);
}

TEST(WilsonInterval, NarrowsWithMoreTrials) {
  const Interval small = wilson_interval(5, 10);
  const Interval large = wilson_interval(50, 100);
  EXPECT_LT(large.high - large.low, small.high - small.low);
}

TEST(WilsonInterval, NoTrialsIsTheWholeRange) {
  const Interval i = wilson_interval(0, 0);
  EXPECT_EQ(i.low, 0.0);
  EXPECT_EQ(i.high, 1.0);
}

TEST(WilsonInterval, RejectsImpossibleCountsWithTheCounts) {
  try {
    wilson_interval(11, 10);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("11/10"), std::string::npos) << e.what();
  }
}

TEST(McNemarExact, EqualDiscordanceIsNoEvidence) {
  EXPECT_DOUBLE_EQ(mcnemar_exact_p(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(mcnemar_exact_p(4, 4), 1.0);
}

TEST(McNemarExact, MatchesBinomialTailsComputedByHand) {
  // 0 vs 5: 2 * (1/2)^5.
  EXPECT_NEAR(mcnemar_exact_p(0, 5), 0.0625, 1e-12);
  // 1 vs 9: 2 * (1 + 10) / 2^10.
  EXPECT_NEAR(mcnemar_exact_p(1, 9), 22.0 / 1024.0, 1e-12);
  // 2 vs 8: 2 * (1 + 10 + 45) / 2^10.
  EXPECT_NEAR(mcnemar_exact_p(8, 2), 112.0 / 1024.0, 1e-12);
}

TEST(McNemarExact, IsSymmetricAndMonotone) {
  EXPECT_DOUBLE_EQ(mcnemar_exact_p(3, 12), mcnemar_exact_p(12, 3));
  EXPECT_LT(mcnemar_exact_p(0, 20), mcnemar_exact_p(5, 15));
  EXPECT_LT(mcnemar_exact_p(5, 15), mcnemar_exact_p(8, 12));
}

TEST(McNemarExact, StaysFiniteForLargeCounts) {
  const double p = mcnemar_exact_p(400, 600);
  EXPECT_GT(p, 0.0);
  EXPECT_LT(p, 1e-8);
}

}  // namespace
}  // namespace gambench::host
