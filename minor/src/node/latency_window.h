// Percentiles of the last few thousand latencies, for /diagnostics.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace minor {

class LatencyWindow {
 public:
  explicit LatencyWindow(size_t size = 2000) : samples_(size) {}

  void add(double seconds) {
    samples_[next_] = seconds;
    next_ = (next_ + 1) % samples_.size();
    count_ = std::min(count_ + 1, samples_.size());
  }
  size_t count() const { return count_; }
  void clear() { next_ = count_ = 0; }

  /// The q-quantile (0..1) of the samples held, 0 when there are none.
  double quantile(double q) const {
    if (count_ == 0)
      return 0.0;
    std::vector<double> v(samples_.begin(), samples_.begin() + static_cast<long>(count_));
    const size_t k = std::min(count_ - 1, static_cast<size_t>(q * static_cast<double>(count_)));
    std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
    return v[k];
  }

 private:
  std::vector<double> samples_;
  size_t next_ = 0, count_ = 0;
};

}  // namespace minor
