// A minimal valid policy body shared by the broken-plugin fixtures, so each fixture
// differs from a good plugin in exactly one way.
#pragma once

#include <gambench/policy.hpp>

namespace gambench::test {

class StatelessPolicy : public Policy {
 public:
  ConfigSchema config_schema() const override { return {}; }
  TrainSummary train(const Dataset&, const Config&, Progress&) override { return {}; }
  void save(const std::string&) const override {}
  void load(const std::string&) override {}
  void reset(const EpisodeInfo&) override {}
  ActionChunk act(const Observation&) override { return {Action{}}; }
  std::vector<float> embedding() const override { return {}; }
};

}  // namespace gambench::test
