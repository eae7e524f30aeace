// Speed jitter (paper RQ2): a demonstration replayed faster or slower along
// the same path, for the policies' training samples.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <gambench/types.hpp>

namespace gambench::policy_core {

// The action chunk of `horizon` waypoints starting at `start`, on the demonstration's
// time axis stretched by alpha (alpha = e^beta, beta ~ U[-delta, delta]): waypoint k
// is the demonstration at time start + k * alpha, linearly interpolated (position,
// rotation vector and gripper componentwise) and held at the last action past the end.
// alpha = 1 returns the plain chunk; alpha > 1 is faster motion.
inline ActionChunk resample_chunk(const std::vector<Action>& actions, std::size_t start, std::size_t horizon,
                                  double alpha) {
  ActionChunk chunk;
  if (actions.empty()) return chunk;
  chunk.reserve(horizon);
  const double last = static_cast<double>(actions.size() - 1);
  for (std::size_t k = 0; k < horizon; ++k) {
    const double t = std::min(static_cast<double>(start) + static_cast<double>(k) * alpha, last);
    const std::size_t i = static_cast<std::size_t>(std::floor(t));
    const std::size_t j = std::min(i + 1, actions.size() - 1);
    const double w = t - static_cast<double>(i);
    Action a;
    for (int d = 0; d < 3; ++d) {
      a.position[d] = (1 - w) * actions[i].position[d] + w * actions[j].position[d];
      a.rotation[d] = (1 - w) * actions[i].rotation[d] + w * actions[j].rotation[d];
    }
    a.gripper = (1 - w) * actions[i].gripper + w * actions[j].gripper;
    chunk.push_back(a);
  }
  return chunk;
}

}  // namespace gambench::policy_core
