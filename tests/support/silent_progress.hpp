// A training progress sink for tests and benchmarks: hears nothing, never asks to stop.
#pragma once

#include <gambench/progress.hpp>

namespace gambench::test {

class SilentProgress final : public Progress {
 public:
  void report(const ProgressUpdate&) override {}
  bool stop_requested() const override { return false; }
};

}  // namespace gambench::test
