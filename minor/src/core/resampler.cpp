#include "minor/resampler.h"

#include <algorithm>
#include <cmath>

namespace minor {

std::vector<double> normalizeLogWeights(const std::vector<double>& log_weights) {
  std::vector<double> w(log_weights.size(), 0.0);
  if (w.empty())
    return w;
  const double top = *std::max_element(log_weights.begin(), log_weights.end());
  if (!std::isfinite(top)) {
    std::fill(w.begin(), w.end(), 1.0 / static_cast<double>(w.size()));
    return w;
  }
  double sum = 0.0;
  for (size_t i = 0; i < w.size(); ++i) {
    w[i] = std::exp(log_weights[i] - top);
    sum += w[i];
  }
  for (double& x : w)
    x /= sum;
  return w;
}

double effectiveSampleSize(const std::vector<double>& weights) {
  double sq = 0.0;
  for (double x : weights)
    sq += x * x;
  return sq > 0.0 ? 1.0 / sq : 0.0;
}

std::vector<int> lowVarianceResample(const std::vector<double>& weights, double u) {
  const size_t n = weights.size();
  std::vector<int> parents(n, 0);
  if (n == 0)
    return parents;
  const double step = 1.0 / static_cast<double>(n);
  double r = u * step;
  double c = weights[0];
  size_t i = 0;
  for (size_t m = 0; m < n; ++m) {
    const double target = r + static_cast<double>(m) * step;
    while (target > c && i + 1 < n)
      c += weights[++i];
    parents[m] = static_cast<int>(i);
  }
  return parents;
}

}  // namespace minor
