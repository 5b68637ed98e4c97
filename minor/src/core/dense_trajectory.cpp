#include "minor/dense_trajectory.h"

#include <algorithm>
#include <cmath>

namespace minor {

namespace {

constexpr double kSameStamp = 1e-9;  // s

// How far along the odometry path from `a` to `b` the pose `t` lies, in [0, 1].
double pathFraction(const Pose2D& a, const Pose2D& t, const Pose2D& b) {
  const Pose2D ab = a.between(b), at = a.between(t);
  const double dist = std::hypot(ab.x, ab.y), turn = std::abs(ab.theta);
  double f = 1.0;
  if (dist > 1e-3)
    f = std::hypot(at.x, at.y) / dist;
  else if (turn > 1e-3)
    f = std::abs(at.theta) / turn;
  return std::clamp(f, 0.0, 1.0);
}

}  // namespace

void spliceTracked(const std::vector<TrackedMotion>& tracked, std::vector<ScanStamp>* scans) {
  std::optional<Pose2D> chain, anchor, raw_prev;
  size_t k = 0;
  for (size_t i = 0; i < scans->size(); ++i) {
    ScanStamp& s = (*scans)[i];
    while (k < tracked.size() && tracked[k].stamp < s.stamp - kSameStamp)
      ++k;
    if (!s.odom)
      continue;
    const Pose2D raw = *s.odom;
    if (!s.updated && anchor && k < tracked.size() &&
        std::abs(tracked[k].stamp - s.stamp) < kSameStamp)
      s.odom = anchor->compose(tracked[k].motion);
    else if (chain && raw_prev)
      s.odom = chain->compose(raw_prev->between(raw));
    chain = s.odom;
    raw_prev = raw;
    if (s.updated)
      anchor = s.odom;
  }
}

std::vector<StampedPose> denseTrajectory(const std::vector<ScanStamp>& scans,
                                         const std::vector<StampedPose>& history) {
  // The odometry at every processed scan.
  std::vector<std::optional<Pose2D>> history_odom(history.size());
  for (size_t i = 0, h = 0; i < scans.size(); ++i) {
    while (h < history.size() && history[h].stamp < scans[i].stamp - kSameStamp)
      ++h;
    if (h < history.size() && std::abs(history[h].stamp - scans[i].stamp) < kSameStamp)
      history_odom[h] = scans[i].odom;
  }
  std::vector<StampedPose> out;
  size_t next = 0;  // the first processed scan after this one
  for (const ScanStamp& s : scans) {
    while (next < history.size() && history[next].stamp <= s.stamp + kSameStamp)
      ++next;
    if (next == 0)
      continue;
    const StampedPose& anchor = history[next - 1];
    const std::optional<Pose2D>& odom_a = history_odom[next - 1];
    if (std::abs(anchor.stamp - s.stamp) < kSameStamp) {
      out.push_back(anchor);
      continue;
    }
    if (!odom_a || !s.odom) {
      out.push_back({s.stamp, anchor.pose});
      continue;
    }
    Pose2D pose = anchor.pose.compose(odom_a->between(*s.odom));
    if (next < history.size() && history_odom[next]) {
      const Pose2D& odom_b = *history_odom[next];
      const Pose2D c = anchor.pose.compose(odom_a->between(odom_b)).between(history[next].pose);
      const double f = pathFraction(*odom_a, *s.odom, odom_b);
      pose = pose.compose(Pose2D(f * c.x, f * c.y, f * c.theta));
    }
    out.push_back({s.stamp, pose});
  }
  return out;
}

}  // namespace minor
