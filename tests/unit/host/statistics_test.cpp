#include "report/statistics.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include "../../support/expect_throws_message.hpp"

namespace gambench::host {
namespace {

using ::testing::HasSubstr;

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
  GAMBENCH_EXPECT_THROWS_MESSAGE(wilson_interval(11, 10), std::invalid_argument, HasSubstr("11/10"));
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



// Every training seed x configuration x noise seed of one stratum, solved as `solved` says.
template <typename Solved>
std::vector<GroupedOutcome> grid(std::int64_t stratum, int seeds, int configurations, int noise_seeds, Solved solved) {
  std::vector<GroupedOutcome> out;
  for (int s = 0; s < seeds; ++s) {
    for (int c = 0; c < configurations; ++c) {
      for (int n = 0; n < noise_seeds; ++n) out.push_back({stratum, s, c, static_cast<bool>(solved(s, c, n))});
    }
  }
  return out;
}

TEST(GroupedBootstrap, AllSolvedAndNoneSolvedGiveDegenerateIntervals) {
  const Interval all = grouped_bootstrap_interval(grid(0, 3, 24, 3, [](int, int, int) { return true; }));
  EXPECT_DOUBLE_EQ(all.low, 1.0);
  EXPECT_DOUBLE_EQ(all.high, 1.0);
  const Interval none = grouped_bootstrap_interval(grid(0, 3, 24, 3, [](int, int, int) { return false; }));
  EXPECT_DOUBLE_EQ(none.low, 0.0);
  EXPECT_DOUBLE_EQ(none.high, 0.0);
}

// Half the episodes solved either way; only where the variation sits differs.
TEST(GroupedBootstrap, DisagreeingTrainingSeedsWidenTheIntervalFarBeyondWilson) {
  const auto outcomes = grid(0, 2, 24, 3, [](int s, int, int) { return s == 0; });
  const Interval seeds = grouped_bootstrap_interval(outcomes);
  const Interval wilson = wilson_interval(72, 144);
  EXPECT_LT(seeds.low, 0.05);
  EXPECT_GT(seeds.high, 0.95);
  EXPECT_GT(wilson.low, 0.4);
}

TEST(GroupedBootstrap, ConfigurationsSolvedAllOrNothingAreWiderThanMixedOnes) {
  const Interval clustered = grouped_bootstrap_interval(grid(0, 1, 24, 4, [](int, int c, int) { return c % 2 == 0; }));
  const Interval mixed = grouped_bootstrap_interval(grid(0, 1, 24, 4, [](int, int, int n) { return n % 2 == 0; }));
  EXPECT_GT(clustered.high - clustered.low, 0.25);
  EXPECT_LE(clustered.low, 0.5);
  EXPECT_GE(clustered.high, 0.5);
  EXPECT_DOUBLE_EQ(mixed.low, 0.5);  // every configuration is half solved: nothing to resample
  EXPECT_DOUBLE_EQ(mixed.high, 0.5);
}

TEST(GroupedBootstrap, StrataWeighEquallyWhateverTheirSize) {
  auto outcomes = grid(0, 1, 4, 1, [](int, int, int) { return true; });
  const auto other = grid(1, 1, 40, 3, [](int, int, int) { return false; });
  outcomes.insert(outcomes.end(), other.begin(), other.end());
  const Interval i = grouped_bootstrap_interval(outcomes);
  EXPECT_DOUBLE_EQ(i.low, 0.5);
  EXPECT_DOUBLE_EQ(i.high, 0.5);
}

TEST(GroupedBootstrap, IsDeterministicInItsSeed) {
  const auto outcomes = grid(0, 3, 24, 3, [](int s, int c, int n) { return (s + c * 7 + n) % 3 == 0; });
  const Interval a = grouped_bootstrap_interval(outcomes, 500, 11);
  const Interval b = grouped_bootstrap_interval(outcomes, 500, 11);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
}

TEST(GroupedBootstrap, RefusesNoOutcomesAndNoReplicates) {
  EXPECT_THROW(grouped_bootstrap_interval({}), std::invalid_argument);
  EXPECT_THROW(grouped_bootstrap_interval({{0, 0, 0, true}}, 0), std::invalid_argument);
}

TEST(NormalisedEntropy, OneModeIsZeroAndEqualModesAreOne) {
  EXPECT_DOUBLE_EQ(*normalised_entropy({10, 0}), 0.0);
  EXPECT_DOUBLE_EQ(*normalised_entropy({0, 7}), 0.0);
  EXPECT_NEAR(*normalised_entropy({5, 5}), 1.0, 1e-12);
  EXPECT_NEAR(*normalised_entropy({4, 4, 4}), 1.0, 1e-12);
  EXPECT_NEAR(*normalised_entropy({3, 1}), 0.8112781244591328, 1e-12);  // H(1/4) in bits
  EXPECT_NEAR(*normalised_entropy({4, 4, 0}), std::log(2.0) / std::log(3.0), 1e-12);  // two of three modes
  EXPECT_DOUBLE_EQ(*normalised_entropy({6}), 0.0);
  EXPECT_FALSE(normalised_entropy({0, 0}).has_value());
  EXPECT_FALSE(normalised_entropy({}).has_value());
}

// Successful episodes of one stratum labelled by mode; failures (-1) are not counted.
std::vector<LabelledOutcome> modes_grid(int seeds, int configurations, int (*mode)(int s, int c, int n)) {
  std::vector<LabelledOutcome> out;
  for (int s = 0; s < seeds; ++s) {
    for (int c = 0; c < configurations; ++c) {
      for (int n = 0; n < 3; ++n) out.push_back({0, s, c, mode(s, c, n)});
    }
  }
  return out;
}

const StratumStatistic kEntropy = [](const std::vector<std::int64_t>& counts) { return normalised_entropy(counts); };

TEST(GroupedBootstrap, EntropyOfOneModeIsZeroAndOfModesMixedEverywhereIsOne) {
  const auto one = grouped_bootstrap(modes_grid(3, 24, [](int, int, int) { return 0; }), 2, kEntropy);
  ASSERT_TRUE(one.has_value());
  EXPECT_DOUBLE_EQ(one->low, 0.0);
  EXPECT_DOUBLE_EQ(one->high, 0.0);
  // Every configuration shows both modes in equal number (noise seeds 0 and 1; 2 fails).
  const auto both = grouped_bootstrap(modes_grid(3, 24, [](int, int, int n) { return n == 2 ? -1 : n; }), 2, kEntropy);
  ASSERT_TRUE(both.has_value());
  EXPECT_NEAR(both->low, 1.0, 1e-12);
  EXPECT_NEAR(both->high, 1.0, 1e-12);
}

TEST(GroupedBootstrap, EntropyOfTrainingSeedsEachStuckInOneModeVariesWithTheSeedsDrawn) {
  // Seed 0 always takes mode 0, seed 1 mode 1: pooled they look balanced, but a
  // replicate that draws one seed twice sees a single mode.
  const auto split = grouped_bootstrap(modes_grid(2, 24, [](int s, int, int) { return s; }), 2, kEntropy);
  ASSERT_TRUE(split.has_value());
  EXPECT_DOUBLE_EQ(split->low, 0.0);
  EXPECT_NEAR(split->high, 1.0, 1e-12);
}

TEST(GroupedBootstrap, NoCountedEpisodeLeavesTheStatisticUndefined) {
  EXPECT_FALSE(grouped_bootstrap(modes_grid(2, 4, [](int, int, int) { return -1; }), 2, kEntropy).has_value());
}

TEST(GroupedBootstrap, RefusesALabelOutOfRange) {
  EXPECT_THROW(grouped_bootstrap({{0, 0, 0, 2}}, 2, kEntropy), std::invalid_argument);
  EXPECT_THROW(grouped_bootstrap({{0, 0, 0, 0}}, 0, kEntropy), std::invalid_argument);
}

}  // namespace
}  // namespace gambench::host
