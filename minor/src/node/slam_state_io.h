// Saved state for the two front ends (the node and slam_offline): reading a
// state file and checking it against the run's parameters before the first
// scan, resuming the mapper from it, writing the mapper's state, and the lines
// that tell the user what happened. The format itself is the core's
// (minor/slam_state.h).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "minor/mapper.h"
#include "minor/resume_localization.h"
#include "minor/slam_state.h"

namespace minor {

/// "X,Y,YAW" (m, m, rad), as --initial-pose and the node's parameters give it.
bool parsePose(const std::string& text, Pose2D* pose, std::string* error);

/// A state file read and found fit for a run with `options`: `notes` say what
/// differs from the saved run (parameters, names this build does not know).
struct ResumeSource {
  std::string path;
  SlamState state;
  std::vector<std::string> notes;
};
bool loadResumeSource(const std::string& path, const SlamOptions& options, ResumeSource* out,
                      std::string* error);

/// Restores `mapper` from a loaded state; `initial_pose` as Mapper::restore.
bool resumeMapper(const ResumeSource& source, const std::optional<Pose2D>& initial_pose,
                  Mapper* mapper, std::string* error);

/// Writes a captured state (Mapper::captureState) atomically, making its
/// folder if missing; `message` says what was written, or why not.
bool writeState(const SlamState& state, const std::string& path, std::string* message);

/// "resumed from FILE (N nodes, M loop closures)".
std::string describeSource(const ResumeSource& source);
/// One line on a resume: its source (describeSource) and how its first scan
/// placed the robot.
std::string describeResume(const std::string& source, const Mapper::ResumeReport& report);
/// How a resume placed the robot in the loaded map, or that it is searching;
/// "" when the saved run simply went on (describeResume says so).
std::string describePlacement(const ResumeLocalization& placement);
/// After a resume from `*source` (describeSource), the describeResume line once
/// the first scan has placed the robot, then `*source` is cleared; nothing
/// before that, after it, or when time went back and the map was reset meanwhile.
std::optional<std::string> resumeLine(const Mapper& mapper, std::string* source);

}  // namespace minor
