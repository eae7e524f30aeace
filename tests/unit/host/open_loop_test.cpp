// Open-loop evaluation: the rotation distance, and errors of policies with known offsets.
#include "evaluation/open_loop.hpp"

#include <cmath>
#include <gtest/gtest.h>

#include "../../plugins/stateless_policy.hpp"
#include "../../support/expect_throws_message.hpp"

namespace gambench::host {
namespace {

TEST(RotationAngleBetween, IsTheGeodesicAngleWhicheverRotationVectorIsUsed) {
  EXPECT_NEAR(rotation_angle_between({0, 0, 0}, {0, 0, 0}), 0.0, 1e-9);
  EXPECT_NEAR(rotation_angle_between({0, 0, 0}, {0, 0, 0.5}), 0.5 * 180 / M_PI, 1e-9);
  EXPECT_NEAR(rotation_angle_between({0.3, -0.2, 1.0}, {0.3, -0.2, 1.0}), 0.0, 1e-6);
  EXPECT_NEAR(rotation_angle_between({0.1, 0.2, 0.3}, {-0.4, 0.5, 0.2}),
              rotation_angle_between({-0.4, 0.5, 0.2}, {0.1, 0.2, 0.3}), 1e-9);
  // (0, pi - e, 0) and (0, -(pi - e), 0) are 2e apart, not 2 pi - 2e.
  const double e = 0.05;
  EXPECT_NEAR(rotation_angle_between({0, M_PI - e, 0}, {0, -(M_PI - e), 0}), 2 * e * 180 / M_PI, 1e-6);
}

// Replays the demo shifted by `offset` metres in x, two actions per chunk.
class ShiftedReplay final : public test::StatelessPolicy {
 public:
  ShiftedReplay(const Demo& demo, double offset) : demo_(demo), offset_(offset) {}
  void reset(const EpisodeInfo&) override { step_ = 0; }
  ActionChunk act(const Observation&) override {
    ActionChunk chunk;
    for (int i = 0; i < 2 && step_ < demo_.actions.size(); ++i, ++step_) {
      Action a = demo_.actions[step_];
      a.position[0] += offset_;
      chunk.push_back(a);
    }
    return chunk;
  }

 private:
  const Demo& demo_;
  double offset_;
  std::size_t step_ = 0;
};

Dataset five_step_demo() {
  Dataset data;
  data.key = "k";
  Demo demo;
  for (int i = 0; i < 5; ++i) {
    demo.observations.emplace_back();
    Action a;
    a.position = {0.1 * i, 0.0, 0.2};
    a.rotation = {0.0, 3.0, 0.0};
    a.gripper = i < 3 ? 1.0 : -1.0;
    demo.actions.push_back(a);
  }
  data.demos.push_back(demo);
  return data;
}

TEST(OpenLoop, MeasuresAKnownOffsetPerChunkAndOverall) {
  const Dataset data = five_step_demo();
  ShiftedReplay exact(data.demos[0], 0.0), shifted(data.demos[0], 0.01);
  const OpenLoopResult same = evaluate_open_loop(exact, "exact", data);
  EXPECT_EQ(same.all.count, 5);
  EXPECT_NEAR(same.all.mean_position(), 0.0, 1e-12);
  EXPECT_NEAR(same.all.mean_rotation(), 0.0, 1e-6);
  const OpenLoopResult off = evaluate_open_loop(shifted, "shifted", data);
  EXPECT_NEAR(off.all.mean_position(), 0.01, 1e-12);
  ASSERT_EQ(off.by_start.size(), 3u);  // chunks of 2, 2 and 1 actions
  EXPECT_EQ(off.by_start[2].count, 1);
  std::size_t observed = 0;
  evaluate_open_loop(shifted, "shifted", data, [&](std::size_t, const EpisodeSpec&, const PolicyStep& step, const Action&) {
    EXPECT_EQ(step.step, static_cast<int>(observed));
    ++observed;
  });
  EXPECT_EQ(observed, 5u);
}

// Returns no actions at all.
class Silent final : public test::StatelessPolicy {
 public:
  ActionChunk act(const Observation&) override { return {}; }
};

TEST(OpenLoop, AnEmptyChunkIsAnErrorNamingThePolicy) {
  Silent silent;
  GAMBENCH_EXPECT_THROWS_MESSAGE(evaluate_open_loop(silent, "quiet", five_step_demo()), std::runtime_error,
                                 ::testing::StrEq("policy 'quiet' returned an empty chunk"));
}

}  // namespace
}  // namespace gambench::host
