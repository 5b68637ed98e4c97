#include "map_files.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace minor {

std::string expandHome(const std::string& path) {
  if (path.size() > 1 && path[0] == '~' && path[1] == '/') {
    const char* home = std::getenv("HOME");
    if (home)
      return std::string(home) + path.substr(1);
  }
  return path;
}

std::string formatTrajectoryCsv(const std::vector<StampedPose>& trajectory) {
  std::string out = "t,x,y,theta\n";
  char buf[160];
  for (const StampedPose& p : trajectory) {
    std::snprintf(buf, sizeof(buf), "%.6f,%.6f,%.6f,%.6f\n", p.stamp, p.pose.x, p.pose.y,
                  p.pose.theta);
    out += buf;
  }
  return out;
}

std::string formatTrajectoryTum(const std::vector<StampedPose>& trajectory) {
  std::string out;
  char buf[160];
  for (const StampedPose& p : trajectory) {
    std::snprintf(buf, sizeof(buf), "%.6f %.6f %.6f 0 0 0 %.9f %.9f\n", p.stamp, p.pose.x, p.pose.y,
                  std::sin(p.pose.theta / 2), std::cos(p.pose.theta / 2));
    out += buf;
  }
  return out;
}

bool saveRenderedMap(const OccupancyRows& map, const std::string& base_in,
                     const std::vector<std::pair<double, double>>& trajectory,
                     std::string* message) {
  const std::string base = expandHome(base_in);
  std::error_code ec;
  const std::filesystem::path parent = std::filesystem::path(base).parent_path();
  if (!parent.empty())
    std::filesystem::create_directories(parent, ec);
  std::string err;
  if (!saveMapServerFiles(map, base, SaveThresholds(), &err) ||
      !savePng(map, base + ".png", trajectory, &err)) {
    *message = err;
    return false;
  }
  *message = "map saved to " + base + ".{pgm,yaml,png,minorgrid} (" + std::to_string(map.width) +
             "x" + std::to_string(map.height) + " cells)";
  return true;
}

bool saveGridCopy(const OccupancyGrid& grid, const std::string& base_in, std::string* message) {
  std::string err;
  if (!saveRawGrid(grid, expandHome(base_in) + ".minorgrid", &err)) {
    *message = err;
    return false;
  }
  return true;
}

bool saveMapFiles(const OccupancyRows& map, const OccupancyGrid& grid, const std::string& base,
                  const std::vector<std::pair<double, double>>& trajectory, std::string* message) {
  return saveRenderedMap(map, base, trajectory, message) && saveGridCopy(grid, base, message);
}

}  // namespace minor
