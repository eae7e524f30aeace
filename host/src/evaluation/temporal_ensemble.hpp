// ACT's temporal ensembling (Zhao et al. 2023): the policy is asked for a chunk at every
// control step, and the action executed at step t is the weighted mean of every chunk's
// prediction for t, weight exp(-m i) with i = 0 the oldest prediction. Positions and
// gripper commands are averaged as numbers, rotations as unit quaternions.
#pragma once

#include <cstddef>
#include <deque>

#include <gambench/types.hpp>

namespace gambench::host {

class TemporalEnsemble final {
 public:
  explicit TemporalEnsemble(double m);  // m >= 0; 0 weighs every prediction alike

  // The chunk act() returned at the current step: its action k is for step now + k.
  void add(const ActionChunk& chunk);
  // The current step's action from every chunk that predicts it, then the next step.
  // The chunk added at this step always predicts it.
  Action next();

 private:
  struct Prediction {
    ActionChunk chunk;
    std::size_t age = 0;  // steps since it was added: its action for now is chunk[age]
  };
  double m_;
  std::deque<Prediction> predictions_;  // oldest first
};

// The weighted mean of rotation vectors through unit quaternions (each turned to the
// first one's hemisphere, since q and -q are one rotation).
Vec3 mean_rotation(const std::vector<Vec3>& rotations, const std::vector<double>& weights);

}  // namespace gambench::host
