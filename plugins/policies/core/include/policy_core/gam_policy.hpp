// The GAM policy (paper §3) and its ablations, one class parameterised by
// which of SAF and ALP it uses. Each variant plugin is this class with its flags.
#pragma once

#include <gambench/policy.hpp>
#include <memory>

namespace gambench::policy_core {

struct GamModel;

struct GamVariant {
  std::string name;  // plugin name, written into and checked against checkpoints
  bool saf = true;   // tokenizer and executor work on SAF canonical shapes
  bool alp = true;   // flow target aligned by arc length
};

class GamPolicy : public Policy {
 public:
  explicit GamPolicy(GamVariant variant);
  ~GamPolicy() override;

  ConfigSchema config_schema() const override;
  TrainSummary train(const Dataset& data, const Config& config, Progress& progress) override;
  void save(const std::string& directory) const override;
  void load(const std::string& directory) override;
  void reset(const EpisodeInfo& episode) override;
  ActionChunk act(const Observation& observation) override;
  std::vector<float> embedding() const override;
  int observed_image_size() const override;
  bool observes_wrist_camera() const override;

 private:
  GamVariant variant_;
  std::unique_ptr<GamModel> model_;
};

}  // namespace gambench::policy_core
