// The spread of a weighted set of poses (particles): what a pose's covariance is
// made of, for the SLAM filter and the localizer alike.
#pragma once

#include <array>
#include <vector>

#include "minor/pose2d.h"

namespace minor {

/// Row-major 3x3 covariance (x, y, heading; m², m·rad, rad²) of `poses` about
/// their weighted mean, the heading's mean taken on the circle so that poses on
/// either side of ±π are close. `weights` sum to 1 and match `poses` in size.
std::array<double, 9> weightedCovariance(const std::vector<Pose2D>& poses,
                                         const std::vector<double>& weights);

}  // namespace minor
