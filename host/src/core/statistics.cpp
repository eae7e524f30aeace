#include "core/statistics.hpp"

#include <algorithm>
#include <cmath>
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

}  // namespace gambench::host
