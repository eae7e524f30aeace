// Byte-pair encoding over sequences of small integer symbols (FAST compresses its
// rounded DCT coefficients with it). Tokens 0..alphabet-1 are the symbols themselves;
// each merge learnt in training adds one token for a pair of tokens.
#pragma once

#include <optional>
#include <utility>
#include <vector>

namespace gambench::action_codecs {

class BytePairEncoding final {
 public:
  // Learns merges on `sequences` (every symbol in 0..alphabet-1) until the vocabulary
  // has `vocabulary` tokens or no pair occurs twice; ties go to the smaller pair.
  // Throws std::invalid_argument on vocabulary < alphabet or a symbol outside it.
  static BytePairEncoding train(const std::vector<std::vector<int>>& sequences, int alphabet, int vocabulary);
  // From learnt merges (what a checkpoint stores): merge i makes token alphabet + i.
  BytePairEncoding(int alphabet, std::vector<std::pair<int, int>> merges);

  int alphabet() const { return alphabet_; }
  int vocabulary() const { return alphabet_ + static_cast<int>(merges_.size()); }
  const std::vector<std::pair<int, int>>& merges() const { return merges_; }

  // Applies the merges in the order they were learnt. Throws std::invalid_argument on a
  // symbol outside the alphabet.
  std::vector<int> encode(const std::vector<int>& symbols) const;
  // The symbols of `tokens`; nothing when a token is outside the vocabulary.
  std::optional<std::vector<int>> decode(const std::vector<int>& tokens) const;

 private:
  int alphabet_;
  std::vector<std::pair<int, int>> merges_;
  std::vector<std::vector<int>> expansion_;  // each token's symbols
};

}  // namespace gambench::action_codecs
