// Where the scan does not pin the pose, odometry decides: in the direction the
// scan leaves free (along a featureless corridor) a match takes the odometry's
// prediction, and elsewhere it is left alone.
#pragma once

#include <array>

#include "minor/pose2d.h"

namespace minor {

struct OdometryFusionOptions {
  /// A direction of the plane is free when the match's information along it
  /// (matchSecantInformation) is below this fraction of that across it. A
  /// synthetic featureless corridor measures 0.03-0.08 on a map written from the
  /// true poses (at 0, 0.5 and 2.0 rad across the grid), more on a particle's
  /// own map; a small room 0.71.
  double free_ratio = 0.25;
  /// The information's step: two cells.
  double step = 0.1;  // m
};

/// The plane's direction the match pins least, and how sharply it pins it and
/// the direction across: from the (x, y) block of `information` (row-major 3x3
/// in x, y, theta; e.g. matchSecantInformation). `weakest` is the smaller eigenvalue
/// (it may be negative where the cost is flat and noisy), `strongest` the larger.
struct FreeDirection {
  double dx = 1.0, dy = 0.0;  // unit vector
  double weakest = 0.0;
  double strongest = 0.0;
};
FreeDirection weakestDirection(const std::array<double, 9>& information);

/// `matched` with its component along the match's free direction (if it has one,
/// see OdometryFusionOptions::free_ratio) taken from `predicted`: there the
/// scan's information is below its own texture (the grid's cell-scale
/// unevenness along a wall), so odometry's, however loose, is the better one
/// (the solution remapping of Zhang et al., "On degeneracy of
/// optimization-based state estimation problems", ICRA 2016). Across that
/// direction, and in heading, the match stands. Returns `matched` unchanged
/// when the scan pins both directions.
Pose2D fuseFreeDirection(const Pose2D& matched, const std::array<double, 9>& information,
                         const Pose2D& predicted,
                         const OdometryFusionOptions& options = OdometryFusionOptions());

}  // namespace minor
