// Open-loop evaluation on demonstrations: the policy acts on each demo's recorded
// observations every time its chunk runs out, and the actions it would execute are
// compared with the demo's own. It separates "predicts the demonstrated actions" from
// "recovers from its own mistakes", which a closed-loop rollout mixes.
#pragma once

#include <cstdint>
#include <functional>
#include <gambench/dataset.hpp>
#include <gambench/policy.hpp>
#include <string>
#include <vector>

#include "evaluation/rollout.hpp"

namespace gambench::host {

// The angle in degrees of the rotation between two rotation vectors (the geodesic
// distance on SO(3)): 0 for the same rotation, whichever of its rotation vectors each is.
double rotation_angle_between(const Vec3& a, const Vec3& b);

// Summed errors of a group of compared actions.
struct OpenLoopErrors {
  double position = 0;  // metres
  double rotation = 0;  // degrees
  double gripper = 0;   // absolute command difference
  std::int64_t count = 0;

  void add(const Action& predicted, const Action& demonstrated);
  double mean_position() const { return count ? position / static_cast<double>(count) : 0.0; }
  double mean_rotation() const { return count ? rotation / static_cast<double>(count) : 0.0; }
  double mean_gripper() const { return count ? gripper / static_cast<double>(count) : 0.0; }
};

struct OpenLoopResult {
  OpenLoopErrors all;
  // By replan number within a demo (0: the chunk taken from the initial scene, which
  // decides where a closed-loop rollout goes).
  std::vector<OpenLoopErrors> by_start;
};

// Told of every compared action: the demo's index, its spec, the step and the
// demonstrated action it was compared with.
using OpenLoopObserver =
    std::function<void(std::size_t demo, const EpisodeSpec& spec, const PolicyStep& step, const Action& demonstrated)>;

// Runs `policy` open loop over every demo of `data` (no demo steps: every count 0).
// Throws std::runtime_error naming `policy_name` for an empty chunk.
OpenLoopResult evaluate_open_loop(Policy& policy, const std::string& policy_name, const Dataset& data,
                                  const OpenLoopObserver& observer = {});

}  // namespace gambench::host
