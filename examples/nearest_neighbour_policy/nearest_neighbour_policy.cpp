// Nearest-neighbour behaviour cloning: remembers every demonstration step's state
// (end effector, gripper, object positions) with the demonstrated actions that
// followed it, and at each call replays the chunk that followed the closest state.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

#include <gambench/plugin.hpp>

namespace {

std::vector<double> state_features(const gambench::Observation& observation) {
  std::vector<double> features(observation.proprio.end_effector.position.begin(),
                               observation.proprio.end_effector.position.end());
  features.push_back(observation.proprio.gripper);
  for (const auto& object : observation.objects) {
    features.insert(features.end(), object.pose.position.begin(), object.pose.position.end());
  }
  return features;
}

class NearestNeighbourPolicy final : public gambench::Policy {
 public:
  gambench::ConfigSchema config_schema() const override {
    gambench::ConfigSchema schema;
    schema.integer("horizon", 4, 1.0, 64.0, "actions replayed per call");
    return schema;
  }

  gambench::TrainSummary train(const gambench::Dataset& data, const gambench::Config& config,
                               gambench::Progress& progress) override {
    horizon_ = static_cast<std::size_t>(config.integer("horizon"));
    memory_.clear();
    for (const auto& demo : data.demos) {
      for (std::size_t t = 0; t < demo.actions.size() && t < demo.observations.size(); ++t) {
        Sample sample{state_features(demo.observations[t]), {}};
        for (std::size_t k = 0; k < horizon_; ++k) {
          sample.chunk.push_back(demo.actions[std::min(t + k, demo.actions.size() - 1)]);
        }
        memory_.push_back(std::move(sample));
      }
      progress.report({"memorise", static_cast<std::int64_t>(memory_.size()), 0, 0.0, {}});
    }
    if (memory_.empty()) throw std::runtime_error("nearest_neighbour: the dataset has no steps");
    return {{{"samples", static_cast<double>(memory_.size())}}};
  }

  void save(const std::string& directory) const override {
    std::ofstream out(std::filesystem::path(directory) / "nearest_neighbour.txt");
    out.precision(17);
    out << horizon_ << " " << memory_.size() << "\n";
    for (const auto& sample : memory_) {
      out << sample.state.size();
      for (double v : sample.state) out << " " << v;
      for (const auto& a : sample.chunk) {
        for (double v : a.position) out << " " << v;
        for (double v : a.rotation) out << " " << v;
        out << " " << a.gripper;
      }
      out << "\n";
    }
  }

  void load(const std::string& directory) override {
    std::ifstream in(std::filesystem::path(directory) / "nearest_neighbour.txt");
    std::size_t count = 0;
    if (!(in >> horizon_ >> count)) throw std::runtime_error("nearest_neighbour: no checkpoint in " + directory);
    memory_.assign(count, {});
    for (auto& sample : memory_) {
      std::size_t dims = 0;
      in >> dims;
      sample.state.resize(dims);
      for (double& v : sample.state) in >> v;
      sample.chunk.resize(horizon_);
      for (auto& a : sample.chunk) in >> a.position[0] >> a.position[1] >> a.position[2] >> a.rotation[0] >>
                                       a.rotation[1] >> a.rotation[2] >> a.gripper;
    }
    if (!in) throw std::runtime_error("nearest_neighbour: truncated checkpoint in " + directory);
  }

  void reset(const gambench::EpisodeInfo&) override {}

  gambench::ActionChunk act(const gambench::Observation& observation) override {
    if (memory_.empty()) throw std::runtime_error("nearest_neighbour: act() before train() or load()");
    const std::vector<double> query = state_features(observation);
    const Sample* best = nullptr;
    double best_distance = std::numeric_limits<double>::infinity();
    for (const auto& sample : memory_) {
      if (sample.state.size() != query.size()) continue;
      double distance = 0;
      for (std::size_t i = 0; i < query.size(); ++i) distance += (sample.state[i] - query[i]) * (sample.state[i] - query[i]);
      if (distance < best_distance) best_distance = distance, best = &sample;
    }
    if (best == nullptr) throw std::runtime_error("nearest_neighbour: observation has a different layout than the demos");
    return best->chunk;
  }

  std::vector<float> embedding() const override { return {}; }

 private:
  struct Sample {
    std::vector<double> state;
    gambench::ActionChunk chunk;
  };
  std::size_t horizon_ = 4;
  std::vector<Sample> memory_;
};

}  // namespace

GAMBENCH_REGISTER_POLICY(NearestNeighbourPolicy, "nearest_neighbour",
                         "out-of-tree example: replays the chunk after the nearest demonstrated state")
