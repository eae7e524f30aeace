// The interface a task plugin implements.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "gambench/config.hpp"
#include "gambench/types.hpp"

namespace gambench::inline GAMBENCH_ABI_NAMESPACE {

// The scripted demonstrator of a task.
class Expert {
 public:
  virtual ~Expert() = default;
  // Draws the strategy and speed profile of this demonstration from seed.
  virtual void reset(const EpisodeSpec& episode, std::uint64_t seed) = 0;
  virtual Action act(const Observation& observation) = 0;
  virtual std::string strategy() const = 0;
  virtual double speed_scale() const = 0;
  // True once the demonstration is complete; a recorded demo ends here.
  virtual bool finished() const = 0;
};

class Task {
 public:
  virtual ~Task() = default;

  virtual ConfigSchema config_schema() const = 0;
  virtual void configure(const Config& config) = 0;

  virtual TaskInfo info() const = 0;
  // The deterministic evaluation grid.
  virtual std::vector<EpisodeSpec> episodes() const = 0;
  // An extra episode drawn from seed (demonstrations, random evaluation).
  virtual EpisodeSpec random_episode(std::uint64_t seed) const = 0;

  virtual Observation reset(const EpisodeSpec& episode) = 0;
  virtual StepResult step(const Action& action) = 0;
  // The expert acts in this task's current episode; it lives no longer than the task.
  virtual std::unique_ptr<Expert> expert() = 0;
  // The current scene from the task's camera at any size (videos); throws if this
  // machine cannot render, with the reason.
  virtual Image render(int width, int height) = 0;
};

}  // namespace gambench::inline GAMBENCH_ABI_NAMESPACE
