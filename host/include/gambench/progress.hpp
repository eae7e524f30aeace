// How a plugin reports progress on long work (training); the host draws it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gambench/types.hpp"

namespace gambench::inline GAMBENCH_ABI_NAMESPACE {

struct ProgressUpdate {
  std::string stage;         // e.g. "tokenizer", "policy"
  std::int64_t step = 0;     // completed steps of this stage
  std::int64_t total = 0;    // steps of this stage
  double samples_per_second = 0.0;
  std::vector<NamedValue> metrics;  // loss terms, perplexity, ...
};

class Progress {
 public:
  virtual ~Progress() = default;
  virtual void report(const ProgressUpdate& update) = 0;
  // A plugin polls this between steps and stops early (leaving a usable model) if set.
  virtual bool stop_requested() const = 0;
};

}  // namespace gambench::inline GAMBENCH_ABI_NAMESPACE
