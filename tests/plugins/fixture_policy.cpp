// A working policy for the host's tests: it learns the mean demonstrated action and
// replays it. Its schema exercises every value kind the config loader checks.
//
// On request it misbehaves, so tests can check that the host survives it: `fault`
// (nan, throw, segfault, hang) in act() or train() (`fault_in`), in every episode or
// only in fixture_task's grid episode `fault_episode` (known by its goal's x = 0.1 i).
// The fault is saved in the checkpoint, so `eval` and `run` meet it as users would.
// Its embedding is the end-effector position it last observed (empty with embedding=false).
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <thread>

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
    schema.choice("fault", "none", {"none", "nan", "throw", "segfault", "hang"}, "misbehave on purpose (tests)");
    schema.choice("fault_in", "act", {"act", "train"}, "where the fault happens");
    schema.integer("fault_episode", -1, -1.0, {}, "fixture_task grid episode of the fault (-1: every episode)");
    schema.real("train_seconds", 0.0, 0.0, 60.0, "seconds train() sleeps, as a long training would take (tests)");
    schema.boolean("embedding", true, "expose the observed end-effector position as the embedding");
    return schema;
  }

  gambench::TrainSummary train(const gambench::Dataset& data, const gambench::Config& config,
                               gambench::Progress& progress) override {
    horizon_ = static_cast<int>(config.integer("horizon"));
    fault_ = config.string("fault");
    fault_in_ = config.string("fault_in");
    fault_episode_ = config.integer("fault_episode");
    embedding_ = config.boolean("embedding");
    if (fault_in_ == "train") misbehave();
    std::this_thread::sleep_for(std::chrono::duration<double>(config.real("train_seconds")));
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
        << mean_.gripper << " " << fault_ << " " << fault_in_ << " " << fault_episode_ << " " << embedding_ << "\n";
    // errno is still the failed write's: nothing runs between it and here.
    if (!out.flush()) {
      throw std::runtime_error("fixture_policy: cannot write " + directory + "/fixture_policy.txt: " + std::strerror(errno));
    }
  }
  void load(const std::string& directory) override {
    std::ifstream in(directory + "/fixture_policy.txt");
    if (!(in >> horizon_ >> mean_.position[0] >> mean_.position[1] >> mean_.position[2] >> mean_.gripper >> fault_ >>
          fault_in_ >> fault_episode_ >> embedding_)) {
      throw std::runtime_error("fixture_policy: no checkpoint in " + directory);
    }
  }

  void reset(const gambench::EpisodeInfo&) override { first_act_ = true; }
  gambench::ActionChunk act(const gambench::Observation& observation) override {
    if (first_act_) {
      first_act_ = false;
      in_fault_episode_ = fault_episode_ < 0;
      for (const auto& object : observation.objects) {
        if (object.name == "goal" && std::lround(object.pose.position[0] / 0.1) == fault_episode_) {
          in_fault_episode_ = true;
        }
      }
    }
    const auto& ee = observation.proprio.end_effector.position;
    observed_ = {static_cast<float>(ee[0]), static_cast<float>(ee[1]), static_cast<float>(ee[2])};
    gambench::ActionChunk chunk(static_cast<std::size_t>(horizon_), mean_);
    if (fault_in_ == "act" && in_fault_episode_) {
      if (fault_ == "nan") chunk.back().position[1] = std::numeric_limits<double>::quiet_NaN();
      misbehave();
    }
    return chunk;
  }
  std::vector<float> embedding() const override { return embedding_ ? observed_ : std::vector<float>{}; }

 private:
  void misbehave() const {
    if (fault_ == "throw") throw std::runtime_error("fixture_policy: the requested fault");
    if (fault_ == "segfault") {
      volatile std::uintptr_t address = 0;  // volatile: the compiler cannot see it is null
      *reinterpret_cast<volatile int*>(address) = 1;
    }
    if (fault_ == "hang") {
      for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
    }
  }

  int horizon_ = 1;
  gambench::Action mean_;
  std::string fault_ = "none", fault_in_ = "act";
  std::int64_t fault_episode_ = -1;
  bool first_act_ = true, in_fault_episode_ = false, embedding_ = true;
  std::vector<float> observed_;
};

}  // namespace

GAMBENCH_REGISTER_POLICY(FixturePolicy, "fixture_policy", "test fixture: replays the mean demonstrated action")
