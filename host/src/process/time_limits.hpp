// How long plugin work may take before the host gives up on it. Generous: a CPU policy
// acts in milliseconds, an episode takes seconds and a default cell well under an hour.
#pragma once

namespace gambench::host {

struct TimeLimits {
  double call_seconds = 300;      // one policy.act() (or any other plugin call of an episode)
  double episode_seconds = 1800;  // one whole episode, reset to last step
  double cell_seconds = 43200;    // one cell of `gambench run`: training and evaluation
};

}  // namespace gambench::host
