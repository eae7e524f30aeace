// A working policy for the host's tests: it learns the mean demonstrated action and
// replays it. Its schema exercises every value kind the config loader checks.
#include <fstream>
#include <stdexcept>

#include <gambench/plugin.hpp>

namespace {

class FixturePolicy final : public gambench::Policy {
 public:
  gambench::ConfigSchema config_schema() const override {
    gambench::ConfigSchema schema;
    schema.integer("model.width", 64, 1.0, 4096.0, "hidden width");
    schema.integer("train.steps", 100, 1.0, {}, "optimiser steps");
    schema.real("train.learning_rate", 1e-3, 0.0, 1.0, "AdamW learning rate");
    schema.boolean("train.vel_loss", true, "use the velocity loss");
    schema.choice("observation", "state", {"rgb", "state"}, "observation mode");
    schema.add({"horizon", gambench::ValueKind::integer, std::nullopt, 1.0, 100.0, {}, "chunk length (required)"});
    schema.add({"loss_weights", gambench::ValueKind::real_list,
                gambench::ConfigValue{std::vector<double>{1.0, 2.0}}, 0.0, {}, {}, "per-term weights"});
    return schema;
  }

  gambench::TrainSummary train(const gambench::Dataset& data, const gambench::Config& config,
                               gambench::Progress& progress) override {
    horizon_ = static_cast<int>(config.integer("horizon"));
    double count = 0;
    mean_ = {};
    mean_.gripper = 0;
    for (const auto& demo : data.demos) {
      for (const auto& action : demo.actions) {
        for (int i = 0; i < 3; ++i) mean_.position[i] += action.position[i];
        for (int i = 0; i < 3; ++i) mean_.rotation[i] += action.rotation[i];
        mean_.gripper += action.gripper;
        count += 1;
      }
    }
    if (count == 0) throw std::runtime_error("fixture_policy: the dataset has no actions");
    for (int i = 0; i < 3; ++i) mean_.position[i] /= count, mean_.rotation[i] /= count;
    mean_.gripper /= count;
    progress.report({"mean", 1, 1, count, {}});
    return {{{"actions", count}}};
  }

  void save(const std::string& directory) const override {
    std::ofstream out(directory + "/fixture_policy.txt");
    out << horizon_ << " " << mean_.position[0] << " " << mean_.position[1] << " " << mean_.position[2] << " "
        << mean_.gripper << "\n";
  }
  void load(const std::string& directory) override {
    std::ifstream in(directory + "/fixture_policy.txt");
    if (!(in >> horizon_ >> mean_.position[0] >> mean_.position[1] >> mean_.position[2] >> mean_.gripper)) {
      throw std::runtime_error("fixture_policy: no checkpoint in " + directory);
    }
  }

  void reset(const gambench::EpisodeInfo&) override {}
  gambench::ActionChunk act(const gambench::Observation&) override {
    return gambench::ActionChunk(static_cast<std::size_t>(horizon_), mean_);
  }
  std::vector<float> embedding() const override { return {}; }

 private:
  int horizon_ = 1;
  gambench::Action mean_;
};

}  // namespace

GAMBENCH_REGISTER_POLICY(FixturePolicy, "fixture_policy", "test fixture: replays the mean demonstrated action")
