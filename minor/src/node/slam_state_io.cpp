#include "slam_state_io.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace minor {

namespace {

std::string fixed(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::string poseText(const Pose2D& p) {
  return "(" + fixed(p.x, 3) + ", " + fixed(p.y, 3) + ", " + fixed(p.theta, 3) + ")";
}

}  // namespace

bool parsePose(const std::string& text, Pose2D* pose, std::string* error) {
  double v[3];
  const char* s = text.c_str();
  for (int i = 0; i < 3; ++i) {
    char* end = nullptr;
    errno = 0;
    v[i] = std::strtod(s, &end);
    const char want = i < 2 ? ',' : '\0';
    if (end == s || errno == ERANGE || !std::isfinite(v[i]) || *end != want) {
      if (error)
        *error = "'" + text + "' is not a pose X,Y,YAW (m, m, rad)";
      return false;
    }
    s = end + (i < 2 ? 1 : 0);
  }
  *pose = Pose2D(v[0], v[1], normalizeAngle(v[2]));
  return true;
}

bool loadResumeSource(const std::string& path, const SlamOptions& options, ResumeSource* out,
                      std::string* error) {
  ResumeSource src;
  src.path = path;
  if (!loadStateFile(path, &src.state, error))
    return false;
  std::vector<std::string> differences;
  std::string why;
  if (!checkResumeOptions(src.state.options, options, &differences, &why)) {
    if (error)
      *error = path + ": " + why;
    return false;
  }
  for (const std::string& d : differences)
    src.notes.push_back("parameter differs from the saved run's: " + d);
  for (const std::string& u : src.state.unread_options)
    src.notes.push_back("saved parameter unknown to this build, ignored: " + u);
  *out = std::move(src);
  return true;
}

bool resumeMapper(const ResumeSource& source, const std::optional<Pose2D>& initial_pose,
                  Mapper* mapper, std::string* error) {
  std::string why;
  if (!mapper->restore(source.state, initial_pose, nullptr, &why)) {
    if (error)
      *error = source.path + ": " + why;
    return false;
  }
  return true;
}

bool writeState(const SlamState& state, const std::string& path, std::string* message) {
  // As the map saver does: the folder is made when missing.
  std::error_code ec;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty())
    std::filesystem::create_directories(parent, ec);
  std::string error;
  if (!saveStateFile(state, path, &error)) {
    *message = error;
    return false;
  }
  *message = "state saved to " + path + " (" + std::to_string(state.nodes.size()) + " nodes, " +
             std::to_string(state.closures.size()) + " loop closures, " +
             std::to_string(state.scans.size()) + " scans)";
  return true;
}

std::string describeSource(const ResumeSource& source) {
  return "resumed from " + source.path + " (" + std::to_string(source.state.nodes.size()) +
         " nodes, " + std::to_string(source.state.closures.size()) + " loop closures)";
}

std::string describeResume(const std::string& source, const Mapper::ResumeReport& r) {
  std::string s = source;
  if (r.pending)
    return s + "; no scan since";
  if (r.continued)
    return s + "; the first scan continued the saved run's odometry";
  s += "; first scan matched from " + poseText(r.start) + " to " + poseText(r.localized);
  if (r.fit)
    s += ", fit " + fixed(*r.fit, 3);
  if (r.stamp_shift != 0.0)
    s += "; the clock started before the saved run's end: its stamps moved by " +
         fixed(r.stamp_shift, 3) + " s";
  return s;
}

std::string describePlacement(const ResumeLocalization& r) {
  const std::string score = r.savedFit() ? " (score " + fixed(*r.savedFit(), 3) + " of the " +
                                               fixed(r.options().min_fit, 2) + " needed)"
                                         : " (no points to score)";
  switch (r.how()) {
    case ResumeLocalization::How::kPending:
      return "localizing in the loaded map: the first scan does not fit the saved pose" + score +
             "; " + std::to_string(r.heldScans()) + " scans held, " + std::to_string(r.searches()) +
             " global searches so far";
    case ResumeLocalization::How::kContinued:
      return "";  // Mapper::ResumeReport says so
    case ResumeLocalization::How::kSavedPose:
      return r.options().check_saved_pose
                 ? "the first scan fits the saved pose" + score
                 : "the saved pose taken unchecked (resume_check_pose false)";
    case ResumeLocalization::How::kSearched: {
      std::string s = "the first scan did not fit the saved pose" + score +
                      ": found by a global search of the loaded map " +
                      fixed(r.placedStamp() - r.firstStamp(), 1) + " s later (" +
                      std::to_string(r.searches()) + " searches); the " +
                      std::to_string(r.placedHeld() - 1) +
                      " scans before it are mapped from odometry";
      if (r.droppedScans())
        s += ", " + std::to_string(r.droppedScans()) + " could not be placed and were dropped";
      return s;
    }
  }
  return "";
}

std::optional<std::string> resumeLine(const Mapper& mapper, std::string* source) {
  if (source->empty() || mapper.resumeReport().pending)
    return std::nullopt;
  std::optional<std::string> line;
  if (mapper.resumeReport().resumed)
    line = describeResume(*source, mapper.resumeReport());
  source->clear();
  return line;
}

}  // namespace minor
