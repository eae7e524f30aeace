#include "report/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>

namespace gambench::host {

Interval wilson_interval(std::int64_t successes, std::int64_t trials) {
  if (trials < 0 || successes < 0 || successes > trials) {
    throw std::invalid_argument("wilson_interval: need 0 <= successes <= trials, got " + std::to_string(successes) +
                                "/" + std::to_string(trials));
  }
  if (trials == 0) return {0.0, 1.0};
  constexpr double z = 1.959963984540054;  // two-sided 95% normal quantile
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
  const double half = z * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n)) / (1.0 + z2 / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double mcnemar_exact_p(std::int64_t only_first, std::int64_t only_second) {
  if (only_first < 0 || only_second < 0) throw std::invalid_argument("mcnemar_exact_p: negative count");
  const std::int64_t n = only_first + only_second;
  if (n == 0) return 1.0;
  const std::int64_t k = std::min(only_first, only_second);
  // P(X <= k) for X ~ Binomial(n, 1/2), summed in log space to stay exact for large n.
  double tail = 0.0;
  for (std::int64_t i = 0; i <= k; ++i) {
    const double log_term = std::lgamma(static_cast<double>(n) + 1) - std::lgamma(static_cast<double>(i) + 1) -
                            std::lgamma(static_cast<double>(n - i) + 1) - static_cast<double>(n) * std::log(2.0);
    tail += std::exp(log_term);
  }
  return std::min(1.0, 2.0 * tail);
}

Interval grouped_bootstrap_interval(const std::vector<GroupedOutcome>& outcomes, int replicates,
                                    std::uint64_t rng_seed) {
  if (outcomes.empty()) throw std::invalid_argument("grouped_bootstrap_interval: no outcomes");
  std::vector<LabelledOutcome> labelled;
  labelled.reserve(outcomes.size());
  for (const auto& o : outcomes) labelled.push_back({o.stratum, o.training_seed, o.configuration, o.success ? 1 : 0});
  // A drawn pair that never ran (a missing cell) adds nothing; all-missing counts 0.
  const StratumStatistic rate = [](const std::vector<std::int64_t>& counts) -> std::optional<double> {
    const std::int64_t episodes = counts[0] + counts[1];
    return episodes > 0 ? static_cast<double>(counts[1]) / static_cast<double>(episodes) : 0.0;
  };
  return *grouped_bootstrap(labelled, 2, rate, replicates, rng_seed);
}

namespace {

// One stratum's label counts for every (seed, configuration) pair, in a grid indexed by
// the stratum's own seed and configuration positions.
struct Stratum {
  std::vector<std::int64_t> seeds, configurations;
  std::vector<std::vector<std::vector<std::int64_t>>> cells;  // [seed][configuration][label]
};

std::vector<Stratum> strata_of(const std::vector<LabelledOutcome>& outcomes, int labels) {
  std::map<std::int64_t, std::map<std::int64_t, std::map<std::int64_t, std::vector<std::int64_t>>>> grouped;
  for (const auto& o : outcomes) {
    if (o.label < -1 || o.label >= labels) throw std::invalid_argument("grouped_bootstrap: a label is out of range");
    auto& cell = grouped[o.stratum][o.training_seed][o.configuration];
    cell.resize(static_cast<std::size_t>(labels), 0);
    if (o.label >= 0) ++cell[static_cast<std::size_t>(o.label)];
  }
  std::vector<Stratum> strata;
  for (const auto& [id, by_seed] : grouped) {
    Stratum stratum;
    std::map<std::int64_t, std::size_t> position;
    for (const auto& [seed, by_configuration] : by_seed) {
      stratum.seeds.push_back(seed);
      for (const auto& entry : by_configuration) position.emplace(entry.first, 0);
    }
    for (auto& [configuration, index] : position) {
      index = stratum.configurations.size();
      stratum.configurations.push_back(configuration);
    }
    stratum.cells.assign(stratum.seeds.size(), std::vector<std::vector<std::int64_t>>(
                                                   position.size(), std::vector<std::int64_t>(static_cast<std::size_t>(labels), 0)));
    std::size_t s = 0;
    for (const auto& [seed, by_configuration] : by_seed) {
      for (const auto& [configuration, cell] : by_configuration) stratum.cells[s][position[configuration]] = cell;
      ++s;
    }
    strata.push_back(std::move(stratum));
  }
  return strata;
}

double percentile(const std::vector<double>& sorted, double q) {
  const double at = q * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(at));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (at - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

}  // namespace

std::optional<Interval> grouped_bootstrap(const std::vector<LabelledOutcome>& outcomes, int labels,
                                          const StratumStatistic& statistic, int replicates, std::uint64_t rng_seed) {
  if (outcomes.empty()) throw std::invalid_argument("grouped_bootstrap: no outcomes");
  if (labels < 1) throw std::invalid_argument("grouped_bootstrap: labels must be at least 1");
  if (replicates < 1) throw std::invalid_argument("grouped_bootstrap: replicates must be at least 1");
  const std::vector<Stratum> strata = strata_of(outcomes, labels);
  std::mt19937_64 rng(rng_seed);
  std::vector<double> means;
  means.reserve(static_cast<std::size_t>(replicates));
  std::vector<std::size_t> drawn_seeds, drawn_configurations;
  std::vector<std::int64_t> counts(static_cast<std::size_t>(labels));
  for (int r = 0; r < replicates; ++r) {
    double sum = 0;
    int defined = 0;
    for (const auto& stratum : strata) {
      std::uniform_int_distribution<std::size_t> seed_of(0, stratum.seeds.size() - 1);
      std::uniform_int_distribution<std::size_t> configuration_of(0, stratum.configurations.size() - 1);
      drawn_seeds.resize(stratum.seeds.size());
      drawn_configurations.resize(stratum.configurations.size());
      for (auto& d : drawn_seeds) d = seed_of(rng);
      for (auto& d : drawn_configurations) d = configuration_of(rng);
      std::fill(counts.begin(), counts.end(), 0);
      for (const std::size_t s : drawn_seeds) {
        for (const std::size_t c : drawn_configurations) {
          for (std::size_t l = 0; l < counts.size(); ++l) counts[l] += stratum.cells[s][c][l];
        }
      }
      if (const auto value = statistic(counts)) sum += *value, ++defined;
    }
    if (defined > 0) means.push_back(sum / static_cast<double>(defined));
  }
  if (means.empty()) return std::nullopt;
  std::sort(means.begin(), means.end());
  return Interval{percentile(means, 0.025), percentile(means, 0.975)};
}

std::optional<double> normalised_entropy(const std::vector<std::int64_t>& counts) {
  std::int64_t total = 0;
  for (const auto c : counts) total += c;
  if (total <= 0) return std::nullopt;
  if (counts.size() < 2) return 0.0;
  double entropy = 0;
  for (const auto c : counts) {
    if (c <= 0) continue;
    const double p = static_cast<double>(c) / static_cast<double>(total);
    entropy -= p * std::log(p);
  }
  return entropy / std::log(static_cast<double>(counts.size()));
}

}  // namespace gambench::host
