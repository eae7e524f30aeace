// FNV-1a over bytes, 64 bits: the one hash behind the cache's content keys and the
// policies' instruction-word buckets. It names artefacts, it does not guard them: any
// change of what a key hashes gives another name, and that is all a key must do.
// Header-only.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include "gambench/abi.hpp"

namespace gambench::inline GAMBENCH_ABI_NAMESPACE {

class Fnv1a final {
 public:
  static constexpr std::uint64_t kOffsetBasis = 14695981039346656037ULL;
  static constexpr std::uint64_t kPrime = 1099511628211ULL;

  constexpr Fnv1a& update(std::string_view bytes) {
    for (unsigned char c : bytes) hash_ = (hash_ ^ c) * kPrime;
    return *this;
  }
  constexpr std::uint64_t value() const { return hash_; }
  // 16 lower-case hex digits.
  std::string hex() const {
    char text[17];
    std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(hash_));
    return text;
  }

 private:
  std::uint64_t hash_ = kOffsetBasis;
};

constexpr std::uint64_t fnv1a(std::string_view bytes) { return Fnv1a().update(bytes).value(); }

}  // namespace gambench::inline GAMBENCH_ABI_NAMESPACE
