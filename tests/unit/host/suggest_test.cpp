#include "config/suggest.hpp"

#include <gtest/gtest.h>

namespace gambench::host {
namespace {

TEST(EditDistance, CountsInsertionsDeletionsSubstitutionsAndSwaps) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("width", "width"), 0u);
  EXPECT_EQ(edit_distance("widht", "width"), 1u);  // adjacent swap
  EXPECT_EQ(edit_distance("wdth", "width"), 1u);
  EXPECT_EQ(edit_distance("widths", "width"), 1u);
  EXPECT_EQ(edit_distance("wodth", "width"), 1u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
}

TEST(Nearest, SuggestsAPlausibleTypo) {
  const std::vector<std::string> keys = {"model.width", "model.depth", "train.steps"};
  EXPECT_EQ(nearest("model.widht", keys), "model.width");
  EXPECT_EQ(nearest("train.step", keys), "train.steps");
}

TEST(Nearest, SuggestsNothingForAnUnrelatedWord) {
  const std::vector<std::string> keys = {"model.width", "model.depth"};
  EXPECT_EQ(nearest("codebook_size", keys), std::nullopt);
  EXPECT_EQ(nearest("x", {}), std::nullopt);
}

}  // namespace
}  // namespace gambench::host
