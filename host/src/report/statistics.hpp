// Interval estimates and paired tests for success rates.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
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

// The same bootstrap for any statistic of a stratum's episodes that depends only on how
// many of them carry each label: a success rate (labels fail/success), or the entropy of
// the modes of the successful episodes. An episode's label is in [0, labels), or -1
// where the statistic does not count it (a failure, for the modes).
struct LabelledOutcome {
  std::int64_t stratum = 0;
  std::int64_t training_seed = 0;
  std::int64_t configuration = 0;
  int label = -1;
};
// A stratum's statistic from its label counts; nullopt where it is undefined (no
// successful episode to take modes from), and then left out of that replicate's mean.
using StratumStatistic = std::function<std::optional<double>(const std::vector<std::int64_t>& counts)>;

// Percentile 95% interval of the mean of `statistic` over strata, resampling within each
// stratum its training seeds and configurations as grouped_bootstrap_interval does;
// nullopt if no replicate has a defined value. Throws std::invalid_argument for no
// outcomes, labels < 1, a label out of range or replicates < 1.
std::optional<Interval> grouped_bootstrap(const std::vector<LabelledOutcome>& outcomes, int labels,
                                          const StratumStatistic& statistic, int replicates = 2000,
                                          std::uint64_t rng_seed = 0);

// The Shannon entropy of the counts over their number of categories, divided by its
// maximum, log(categories): 0 when every count is in one category, 1 when all are equal.
// nullopt for no counts at all; 0 for fewer than two categories.
std::optional<double> normalised_entropy(const std::vector<std::int64_t>& counts);

}  // namespace gambench::host
