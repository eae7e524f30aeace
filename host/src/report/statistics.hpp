// Interval estimates and paired tests for success rates.
#pragma once

#include <cstdint>
#include <vector>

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

// One episode as the seed bootstrap sees it: its stratum (a task or table column), the
// training seed of the policy and the grid configuration it ran; episodes that share a
// configuration (its noise seeds) are resampled together.
struct GroupedOutcome {
  std::int64_t stratum = 0;
  std::int64_t training_seed = 0;
  std::int64_t configuration = 0;
  bool success = false;
};

// Percentile 95% interval of the mean success rate over strata (each stratum weighted
// equally), by a stratified two-way bootstrap: within every stratum and replicate,
// the training seeds and the grid configurations are each drawn with replacement, and
// the replicate's rate is over every episode of a drawn (seed, configuration) pair,
// counted with multiplicity. Seeds and configurations are the two sources of
// variation a Wilson interval ignores: with 3 training seeds and 24 configurations,
// 216 episodes are far fewer than 216 independent trials. Deterministic in rng_seed.
// Throws std::invalid_argument for no outcomes or replicates < 1.
Interval grouped_bootstrap_interval(const std::vector<GroupedOutcome>& outcomes, int replicates = 2000,
                                    std::uint64_t rng_seed = 0);

}  // namespace gambench::host
