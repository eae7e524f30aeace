// ACT's temporal ensembling: the maths of the average over overlapping chunks.
#include "evaluation/temporal_ensemble.hpp"

#include <cmath>
#include <gtest/gtest.h>

#include "../../support/expect_throws_message.hpp"

namespace gambench::host {
namespace {

Action at(double x, double yaw = 0.0, double gripper = 1.0) { return {{x, 0.5 * x, 0.1}, {0, 0, yaw}, gripper}; }

// A chunk of `size` actions along the line x(t) = 0.01 t, starting at step `from`.
ActionChunk linear_chunk(int from, int size) {
  ActionChunk chunk;
  for (int k = 0; k < size; ++k) chunk.push_back(at(0.01 * (from + k), 0.02 * (from + k)));
  return chunk;
}

void expect_near(const Action& a, const Action& b) {
  for (std::size_t c = 0; c < 3; ++c) {
    EXPECT_NEAR(a.position[c], b.position[c], 1e-12);
    EXPECT_NEAR(a.rotation[c], b.rotation[c], 1e-12);
  }
  EXPECT_NEAR(a.gripper, b.gripper, 1e-12);
}

TEST(TemporalEnsemble, ConstantChunksGiveTheConstant) {
  TemporalEnsemble ensemble(0.01);
  for (int t = 0; t < 12; ++t) {
    ensemble.add(ActionChunk(5, at(0.3, 0.7, -1.0)));
    expect_near(ensemble.next(), at(0.3, 0.7, -1.0));
  }
}

// Chunks that agree on one trajectory (each starts where the last one is by then)
// average to that trajectory at every step, whatever the weights.
TEST(TemporalEnsemble, ChunksOnOneLineGiveTheLine) {
  for (double m : {0.0, 0.01, 1.0}) {
    TemporalEnsemble ensemble(m);
    for (int t = 0; t < 12; ++t) {
      ensemble.add(linear_chunk(t, 5));
      expect_near(ensemble.next(), at(0.01 * t, 0.02 * t));
    }
  }
}

// Two predictions of one step: the older weighs 1, the newer exp(-m).
TEST(TemporalEnsemble, TheOldestPredictionWeighsOneAndEachNewerOneLess) {
  const double m = 0.5, w = std::exp(-m);
  TemporalEnsemble ensemble(m);
  ensemble.add({at(0.0), at(0.1)});
  ensemble.next();
  ensemble.add({at(0.3), at(0.3)});
  EXPECT_NEAR(ensemble.next().position[0], (0.1 + w * 0.3) / (1 + w), 1e-12);
  // The first chunk is used up: only the second predicts the next step.
  EXPECT_NEAR(ensemble.next().position[0], 0.3, 1e-12);
}

TEST(TemporalEnsemble, RotationsAreAveragedAsRotations) {
  // Yaws of +170 and -170 degrees are 20 degrees apart: their mean is 180, not 0.
  const double yaw = 170.0 * M_PI / 180.0;
  const Vec3 mean = mean_rotation({{0, 0, yaw}, {0, 0, -yaw}}, {1.0, 1.0});
  EXPECT_NEAR(std::abs(mean[2]), M_PI, 1e-9);
  EXPECT_NEAR(mean[0], 0.0, 1e-12);
  const Vec3 quarter = mean_rotation({{0, 0, 0}, {0, 0, 0.4}}, {1.0, 1.0});
  EXPECT_NEAR(quarter[2], 0.2, 1e-12);
}

TEST(TemporalEnsemble, BadUseIsRefused) {
  GAMBENCH_EXPECT_THROWS_MESSAGE(TemporalEnsemble(-0.1), std::invalid_argument,
                                 ::testing::HasSubstr("weight m must be >= 0"));
  TemporalEnsemble ensemble(0.01);
  GAMBENCH_EXPECT_THROWS_MESSAGE(ensemble.next(), std::logic_error, ::testing::HasSubstr("next() before add()"));
  GAMBENCH_EXPECT_THROWS_MESSAGE(ensemble.add({}), std::invalid_argument, ::testing::HasSubstr("an empty chunk"));
}

}  // namespace
}  // namespace gambench::host
