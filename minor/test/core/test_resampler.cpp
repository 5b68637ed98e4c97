#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "minor/resampler.h"
#include "minor/rng.h"

using namespace minor;

TEST(Resampler, NormalizeLogWeightsNeverUnderflows) {
  const std::vector<double> w = normalizeLogWeights({-10000.0, -10001.0, -10000.0});
  ASSERT_EQ(w.size(), 3u);
  EXPECT_NEAR(w[0], w[2], 1e-15);
  EXPECT_NEAR(w[0] / w[1], std::exp(1.0), 1e-9);
  EXPECT_NEAR(std::accumulate(w.begin(), w.end(), 0.0), 1.0, 1e-12);
}

TEST(Resampler, EffectiveSampleSize) {
  EXPECT_NEAR(effectiveSampleSize({0.25, 0.25, 0.25, 0.25}), 4.0, 1e-12);
  EXPECT_NEAR(effectiveSampleSize({1.0, 0.0, 0.0}), 1.0, 1e-12);
  EXPECT_NEAR(effectiveSampleSize({0.5, 0.5, 0.0, 0.0}), 2.0, 1e-12);
}

TEST(Resampler, LowVarianceCountsMatchTheWeights) {
  // Systematic resampling gives each particle floor(N w) or ceil(N w) copies.
  const std::vector<double> w = {0.05, 0.3, 0.15, 0.0, 0.4, 0.1};
  const int n = static_cast<int>(w.size());
  Rng rng(7);
  std::vector<double> total(w.size(), 0.0);
  const int trials = 20000;
  for (int t = 0; t < trials; ++t) {
    const std::vector<int> parents = lowVarianceResample(w, rng.uniform());
    ASSERT_EQ(parents.size(), w.size());
    std::vector<int> count(w.size(), 0);
    for (int p : parents)
      ++count[p];
    for (size_t i = 0; i < w.size(); ++i) {
      EXPECT_GE(count[i], std::floor(n * w[i] - 1e-9));
      EXPECT_LE(count[i], std::ceil(n * w[i] + 1e-9));
      total[i] += count[i];
    }
    for (size_t m = 1; m < parents.size(); ++m)
      EXPECT_LE(parents[m - 1], parents[m]);
  }
  // Unbiased: the mean count is N w.
  for (size_t i = 0; i < w.size(); ++i)
    EXPECT_NEAR(total[i] / trials, n * w[i], 0.02) << i;
}

TEST(Resampler, HeavyParticleAlwaysSurvives) {
  const std::vector<double> w = {0.01, 0.01, 0.96, 0.01, 0.01};
  for (double u : {0.0, 0.3, 0.999}) {
    const std::vector<int> parents = lowVarianceResample(w, u);
    EXPECT_GE(std::count(parents.begin(), parents.end(), 2), 4);
  }
}
