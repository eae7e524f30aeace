#include "action_codecs/bpe.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "../../../../support/expect_throws_message.hpp"

namespace gambench::action_codecs {
namespace {

std::vector<std::vector<int>> repetitive_sequences(int count, int alphabet) {
  std::mt19937 random(7);
  std::uniform_int_distribution<int> symbol(0, alphabet - 1);
  std::vector<std::vector<int>> sequences;
  for (int s = 0; s < count; ++s) {
    std::vector<int> sequence;
    // Runs of a few symbols repeated: what rounded DCT coefficients of smooth chunks look like.
    for (int run = 0; run < 12; ++run) {
      const int a = symbol(random), b = s % 3 == 0 ? a : symbol(random);
      for (int r = 0; r < 4; ++r) sequence.insert(sequence.end(), {a, b});
    }
    sequences.push_back(sequence);
  }
  return sequences;
}

TEST(BytePairEncoding, IsALosslessRoundTripOnItsTrainingSequences) {
  const auto sequences = repetitive_sequences(40, 9);
  const auto bpe = BytePairEncoding::train(sequences, 9, 64);
  std::size_t symbols = 0, tokens = 0;
  for (const auto& sequence : sequences) {
    const auto encoded = bpe.encode(sequence);
    EXPECT_EQ(bpe.decode(encoded), sequence);
    symbols += sequence.size();
    tokens += encoded.size();
  }
  EXPECT_GT(bpe.vocabulary(), 9);
  EXPECT_LT(tokens, symbols / 2);  // the repeated pairs compress
}

TEST(BytePairEncoding, RoundTripsSequencesItNeverSaw) {
  const auto bpe = BytePairEncoding::train(repetitive_sequences(20, 9), 9, 40);
  const std::vector<int> unseen{8, 0, 8, 0, 3, 3, 3, 1, 2, 5};
  EXPECT_EQ(bpe.decode(bpe.encode(unseen)), unseen);
}

TEST(BytePairEncoding, MergesTheMostFrequentPairFirstAndStopsAtTheVocabulary) {
  const std::vector<std::vector<int>> sequences{{0, 1, 0, 1, 0, 1, 2, 3}};
  const auto bpe = BytePairEncoding::train(sequences, 4, 5);
  ASSERT_EQ(bpe.merges().size(), 1u);
  EXPECT_EQ(bpe.merges()[0], (std::pair<int, int>{0, 1}));
  EXPECT_EQ(bpe.encode({0, 1, 0, 1, 0, 1, 2, 3}), (std::vector<int>{4, 4, 4, 2, 3}));
}

TEST(BytePairEncoding, DecodingATokenOutsideTheVocabularyGivesNothing) {
  const auto bpe = BytePairEncoding::train({{0, 1, 0, 1}}, 2, 3);
  EXPECT_FALSE(bpe.decode({0, 3}).has_value());
  EXPECT_FALSE(bpe.decode({-1}).has_value());
  EXPECT_EQ(bpe.decode({}), std::vector<int>{});
}

TEST(BytePairEncoding, RefusesSymbolsOutsideTheAlphabetAndASmallVocabulary) {
  GAMBENCH_EXPECT_THROWS_MESSAGE(BytePairEncoding::train({{0, 5}}, 4, 8), std::invalid_argument,
                                 ::testing::HasSubstr("symbol 5 outside the alphabet 0..3"));
  GAMBENCH_EXPECT_THROWS_MESSAGE(BytePairEncoding::train({{0, 1}}, 4, 3), std::invalid_argument,
                                 ::testing::HasSubstr("smaller than the alphabet"));
  GAMBENCH_EXPECT_THROWS_MESSAGE(BytePairEncoding(2, {{0, 7}}), std::invalid_argument,
                                 ::testing::HasSubstr("a token not yet defined"));
}

}  // namespace
}  // namespace gambench::action_codecs
