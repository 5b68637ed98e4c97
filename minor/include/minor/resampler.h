// Weights and low-variance resampling (report Algorithm 2).
#pragma once

#include <vector>

namespace minor {

/// Turns log-weights into normalised weights in place-safe double precision
/// (subtracting the maximum first, so nothing underflows to all-zero).
std::vector<double> normalizeLogWeights(const std::vector<double>& log_weights);

/// Effective sample size 1 / sum(w^2) of normalised weights.
double effectiveSampleSize(const std::vector<double>& weights);

/// Systematic (low-variance) resampling: returns, for each new particle, the
/// index of its parent. `u` in [0, 1) is the single random offset.
std::vector<int> lowVarianceResample(const std::vector<double>& weights, double u);

}  // namespace minor
