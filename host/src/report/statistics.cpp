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
  if (replicates < 1) throw std::invalid_argument("grouped_bootstrap_interval: replicates must be at least 1");
  // Per stratum: successes and episodes of every (seed, configuration) pair, in a grid
  // indexed by the stratum's own seed and configuration positions.
  struct Stratum {
    std::vector<std::int64_t> seeds, configurations;
    std::vector<std::vector<std::pair<std::int64_t, std::int64_t>>> cells;  // [seed][configuration]
  };
  std::map<std::int64_t, std::map<std::int64_t, std::map<std::int64_t, std::pair<std::int64_t, std::int64_t>>>> grouped;
  for (const auto& o : outcomes) {
    auto& cell = grouped[o.stratum][o.training_seed][o.configuration];
    cell.first += o.success;
    ++cell.second;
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
    stratum.cells.assign(stratum.seeds.size(), std::vector<std::pair<std::int64_t, std::int64_t>>(position.size()));
    std::size_t s = 0;
    for (const auto& [seed, by_configuration] : by_seed) {
      for (const auto& [configuration, cell] : by_configuration) stratum.cells[s][position[configuration]] = cell;
      ++s;
    }
    strata.push_back(std::move(stratum));
  }
  std::mt19937_64 rng(rng_seed);
  std::vector<double> means;
  means.reserve(static_cast<std::size_t>(replicates));
  std::vector<std::size_t> drawn_seeds, drawn_configurations;
  for (int r = 0; r < replicates; ++r) {
    double sum = 0;
    for (const auto& stratum : strata) {
      std::uniform_int_distribution<std::size_t> seed_of(0, stratum.seeds.size() - 1);
      std::uniform_int_distribution<std::size_t> configuration_of(0, stratum.configurations.size() - 1);
      drawn_seeds.resize(stratum.seeds.size());
      drawn_configurations.resize(stratum.configurations.size());
      for (auto& d : drawn_seeds) d = seed_of(rng);
      for (auto& d : drawn_configurations) d = configuration_of(rng);
      std::int64_t successes = 0, episodes = 0;
      for (const std::size_t s : drawn_seeds) {
        for (const std::size_t c : drawn_configurations) {
          successes += stratum.cells[s][c].first;
          episodes += stratum.cells[s][c].second;
        }
      }
      // A drawn pair that never ran (a missing cell) adds nothing; all-missing counts 0.
      sum += episodes > 0 ? static_cast<double>(successes) / static_cast<double>(episodes) : 0.0;
    }
    means.push_back(sum / static_cast<double>(strata.size()));
  }
  std::sort(means.begin(), means.end());
  auto quantile = [&](double q) {
    const double at = q * static_cast<double>(means.size() - 1);
    const auto below = static_cast<std::size_t>(std::floor(at));
    const std::size_t above = std::min(below + 1, means.size() - 1);
    return means[below] + (at - static_cast<double>(below)) * (means[above] - means[below]);
  };
  return {quantile(0.025), quantile(0.975)};
}

}  // namespace gambench::host
