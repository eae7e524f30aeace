#include "action_codecs/bpe.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace gambench::action_codecs {

namespace {

void check_symbols(const std::vector<int>& symbols, int alphabet) {
  for (const int symbol : symbols) {
    if (symbol < 0 || symbol >= alphabet) {
      throw std::invalid_argument("BytePairEncoding: symbol " + std::to_string(symbol) + " outside the alphabet 0.." +
                                  std::to_string(alphabet - 1));
    }
  }
}

// Every occurrence of (pair.first, pair.second), left to right, becomes `token`, in place.
void merge_in_place(std::vector<int>& tokens, const std::pair<int, int>& pair, int token) {
  std::size_t out = 0;
  for (std::size_t i = 0; i < tokens.size(); ++i, ++out) {
    if (i + 1 < tokens.size() && tokens[i] == pair.first && tokens[i + 1] == pair.second) {
      tokens[out] = token;
      ++i;
    } else {
      tokens[out] = tokens[i];
    }
  }
  tokens.resize(out);
}

// The most frequent adjacent pair (the smaller one on a tie) and its count.
std::pair<std::pair<int, int>, int> most_frequent_pair(const std::vector<std::vector<int>>& sequences) {
  std::unordered_map<std::uint64_t, int> counts;
  for (const auto& tokens : sequences) {
    for (std::size_t i = 0; i + 1 < tokens.size(); ++i) {
      ++counts[(static_cast<std::uint64_t>(tokens[i]) << 32) | static_cast<std::uint32_t>(tokens[i + 1])];
    }
  }
  std::uint64_t best_key = 0;
  int best_count = 0;
  for (const auto& [key, count] : counts) {
    if (count > best_count || (count == best_count && key < best_key)) {
      best_key = key;
      best_count = count;
    }
  }
  return {{static_cast<int>(best_key >> 32), static_cast<int>(best_key & 0xffffffffu)}, best_count};
}

}  // namespace

BytePairEncoding BytePairEncoding::train(const std::vector<std::vector<int>>& sequences, int alphabet,
                                         int vocabulary) {
  if (alphabet < 1) throw std::invalid_argument("BytePairEncoding: the alphabet must have a symbol");
  if (vocabulary < alphabet) {
    throw std::invalid_argument("BytePairEncoding: a vocabulary of " + std::to_string(vocabulary) +
                                " is smaller than the alphabet of " + std::to_string(alphabet));
  }
  for (const auto& sequence : sequences) check_symbols(sequence, alphabet);
  std::vector<std::vector<int>> tokens = sequences;
  std::vector<std::pair<int, int>> merges;
  while (alphabet + static_cast<int>(merges.size()) < vocabulary) {
    const auto [pair, count] = most_frequent_pair(tokens);
    if (count < 2) break;
    const int token = alphabet + static_cast<int>(merges.size());
    for (auto& sequence : tokens) merge_in_place(sequence, pair, token);
    merges.push_back(pair);
  }
  return {alphabet, std::move(merges)};
}

BytePairEncoding::BytePairEncoding(int alphabet, std::vector<std::pair<int, int>> merges)
    : alphabet_(alphabet), merges_(std::move(merges)) {
  if (alphabet_ < 1) throw std::invalid_argument("BytePairEncoding: the alphabet must have a symbol");
  for (int symbol = 0; symbol < alphabet_; ++symbol) expansion_.push_back({symbol});
  for (const auto& [left, right] : merges_) {
    const int known = static_cast<int>(expansion_.size());
    if (left < 0 || right < 0 || left >= known || right >= known) {
      throw std::invalid_argument("BytePairEncoding: merge " + std::to_string(known - alphabet_) +
                                  " refers to a token not yet defined");
    }
    std::vector<int> symbols = expansion_[static_cast<std::size_t>(left)];
    const auto& tail = expansion_[static_cast<std::size_t>(right)];
    symbols.insert(symbols.end(), tail.begin(), tail.end());
    expansion_.push_back(std::move(symbols));
  }
}

std::vector<int> BytePairEncoding::encode(const std::vector<int>& symbols) const {
  check_symbols(symbols, alphabet_);
  std::vector<int> tokens = symbols;
  for (std::size_t m = 0; m < merges_.size(); ++m) merge_in_place(tokens, merges_[m], alphabet_ + static_cast<int>(m));
  return tokens;
}

std::optional<std::vector<int>> BytePairEncoding::decode(const std::vector<int>& tokens) const {
  std::vector<int> symbols;
  for (const int token : tokens) {
    if (token < 0 || token >= vocabulary()) return std::nullopt;
    const auto& part = expansion_[static_cast<std::size_t>(token)];
    symbols.insert(symbols.end(), part.begin(), part.end());
  }
  return symbols;
}

}  // namespace gambench::action_codecs
