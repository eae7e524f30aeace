// The scale a run changes: one value, handed to a child as JSON and read back whole.
#include "config/scale_overrides.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "config/config_loader.hpp"
#include "../../support/expect_throws_message.hpp"

namespace gambench::host {
namespace {

using ::testing::HasSubstr;

ScaleOverrides every_field() {
  ScaleOverrides scale;
  scale.smoke = true;
  scale.settings = {"train.steps=3", "model.width=64"};
  scale.demos_per_task = 7;
  scale.training_seeds = {0, 2};
  scale.noise_seeds = {1};
  scale.call_seconds = 2.5;
  scale.episode_seconds = 600;
  scale.cell_seconds = 3600;
  return scale;
}

TEST(ScaleOverrides, JsonRoundTripsEveryField) {
  EXPECT_EQ(parse_scale_overrides(scale_overrides_json(every_field()), "--scale"), every_field());
  EXPECT_EQ(parse_scale_overrides(scale_overrides_json({}), "--scale"), ScaleOverrides{});
  ScaleOverrides only_limit;
  only_limit.episode_seconds = 0.25;
  EXPECT_EQ(parse_scale_overrides(scale_overrides_json(only_limit), "--scale"), only_limit);
}

TEST(ScaleOverrides, EmptyMeansTheFilesOwnScale) {
  EXPECT_TRUE(ScaleOverrides{}.empty());
  EXPECT_FALSE(every_field().empty());
  EXPECT_EQ(describe_scale({}), "");
}

TEST(ScaleOverrides, TheRecordReadsAsTheFlagsAPersonTypes) {
  EXPECT_EQ(describe_scale(every_field()),
            "--smoke --set train.steps=3 --set model.width=64 --demos-per-task 7 --training-seeds 0,2 "
            "--noise-seeds 1 --call-timeout 2.5 --episode-timeout 600 --cell-timeout 3600");
}

TEST(ScaleOverrides, TextThatIsNotOverridesIsNamedWithItsOption) {
  for (const std::string text : {"", "[1, 2]", R"({"training_seeds": "0,1"})", R"({"smoke": 3})"}) {
    GAMBENCH_EXPECT_THROWS_MESSAGE(parse_scale_overrides(text, "--scale"), ConfigErrors,
                                   HasSubstr("--scale: not the scale overrides"))
        << text;
  }
}

}  // namespace
}  // namespace gambench::host
