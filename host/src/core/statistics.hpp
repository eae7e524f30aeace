// Interval estimates and paired tests for success rates.
#pragma once

#include <cstdint>

namespace gambench::host {

struct Interval {
  double low = 0.0;   // proportions in [0, 1]
  double high = 0.0;
};

// Wilson score interval for successes/trials at 95% confidence; [0, 1] for 0 trials.
Interval wilson_interval(std::int64_t successes, std::int64_t trials);

// Exact (binomial) two-sided McNemar p-value from the discordant pair counts:
// only_first = episodes the first arm solved and the second did not, and vice versa.
double mcnemar_exact_p(std::int64_t only_first, std::int64_t only_second);

}  // namespace gambench::host
