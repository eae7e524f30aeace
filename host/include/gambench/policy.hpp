// The interface a policy plugin implements.
#pragma once

#include <string>
#include <vector>

#include "gambench/config.hpp"
#include "gambench/dataset.hpp"
#include "gambench/progress.hpp"
#include "gambench/types.hpp"

namespace gambench::inline GAMBENCH_ABI_NAMESPACE {

struct TrainSummary {
  std::vector<NamedValue> metrics;  // final losses, tokenizer MAE and perplexity, ...
};

class Policy {
 public:
  virtual ~Policy() = default;

  // The keys train() accepts, with defaults; the constructor must stay cheap because
  // the host creates each plugin once when it is loaded, to check it and read this.
  virtual ConfigSchema config_schema() const = 0;

  virtual TrainSummary train(const Dataset& data, const Config& config, Progress& progress) = 0;
  // A checkpoint is a directory the policy owns; load() refuses one it did not write.
  virtual void save(const std::string& directory) const = 0;
  virtual void load(const std::string& directory) = 0;

  virtual void reset(const EpisodeInfo& episode) = 0;
  virtual ActionChunk act(const Observation& observation) = 0;
  // The hidden state that produced the last chunk (GAM: h_intent); empty if none.
  virtual std::vector<float> embedding() const = 0;
  // The square frame size a trained or loaded policy observes (0: it needs no frame);
  // the host has the task render observations at this size.
  virtual int observed_image_size() const { return 0; }
  // Whether it also observes the gripper camera's frame (Observation::wrist_rgb), at
  // the same size; the host then has the task render it.
  virtual bool observes_wrist_camera() const { return false; }
};

}  // namespace gambench::inline GAMBENCH_ABI_NAMESPACE
