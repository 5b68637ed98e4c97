// Issue 13: no input can crash the core or grow it without bound, and no output
// file is ever left half written. Each test is named after the defect it fixed.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "minor/atomic_file.h"
#include "minor/map_export.h"
#include "minor/mapper.h"
#include "synthetic_world.h"

using namespace minor;

namespace {

SyntheticWorld room() {
  SyntheticWorld w;
  w.addPolygon({{-3.0, -2.0}, {5.0, -2.0}, {5.0, 3.0}, {-3.0, 3.0}});
  w.addBox(1.0, 0.5, 0.4, 0.3);
  return w;
}

SlamOptions options() {
  SlamOptions o;
  o.particles = 4;
  o.threads = 2;
  o.scan.match_point_spacing = 0.05;
  o.scan.no_return_clear_range = 2.0;  // as the node ships
  return o;
}

ScanInput input(const LaserScan& scan, double stamp, const std::optional<Pose2D>& odom,
                const ScanOptions& so) {
  ScanInput in{stamp, {}, odom};
  EXPECT_EQ(convertScan(scan, LaserMount(), so, &in.points), ScanStatus::kOk);
  return in;
}

size_t tiles(const Mapper& m) {
  size_t n = 0;
  for (const Particle& p : m.filter().particles())
    n += p.map.tileCount();
  return n;
}

std::string readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Runs `body` in a child whose files may grow to `limit` bytes at most (a full
// disk, as far as the writer can tell); returns the child's exit status.
template <typename F>
int withFileSizeLimit(rlim_t limit, F body) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);  // a failed write, not a killed process
    struct rlimit rl = {limit, limit};
    setrlimit(RLIMIT_FSIZE, &rl);
    _exit(body() ? 0 : 1);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

// 13.1: one scan with beams at 1e5 m (range_max 1e9), then scans with hits at
// 1000 m, made the renderer allocate the bounding box and the grids a tile for
// every cell a kilometre-long ray crossed (std::bad_alloc).
TEST(Hardening, DistantHitsDoNotGrowTheMapWithoutBound) {
  const SyntheticWorld w = room();
  Mapper m(options());
  Rng rng(3);
  m.addScan(input(w.scan(Pose2D(), 360, -kPi, kPi / 180, 0.1, 10.0, 0.01, &rng), 1.0, Pose2D(),
                  m.options().scan));
  const size_t normal = tiles(m);
  LaserScan far;
  far.angle_min = -0.1;
  far.angle_increment = 0.05;
  far.angle_max = 0.05;
  far.range_min = 0.1;
  far.range_max = 1e9;
  far.ranges = {1e5f, 1e5f, 1e5f, 1e5f};
  m.addScan(input(far, 2.0, Pose2D(0.0, 0.0, 0.3), m.options().scan));
  LaserScan km = w.scan(Pose2D(), 360, -kPi, kPi / 180, 0.1, 2000.0);
  km.ranges.assign(km.ranges.size(), 1000.0f);
  for (int i = 0; i < 3; ++i)
    m.addScan(input(km, 3.0 + i, Pose2D(0.0, 0.0, 0.3 * (i + 2)), m.options().scan));
  // Hits beyond max_range (100 m) only clear no_return_clear_range: the map
  // grows by no more than a few tiles per particle.
  EXPECT_LT(tiles(m), normal + 4 * 10) << "tiles before: " << normal;
  const DenseMap rendered = renderMap(m.filter().bestScans(), 0.05);
  EXPECT_LT(static_cast<double>(rendered.width) * rendered.height, 1e6);
  EXPECT_TRUE(m.filter().initialized());
}

// 13.1: the renderer drew whatever the poses said; a pose far outside the map
// area is left out, as the grid already left it out.
TEST(Hardening, TheRendererLeavesOutPosesBeyondTheMapArea) {
  auto scan = std::make_shared<CompactScan>();
  scan->hits = {1.0f, 0.0f, 0.0f, 1.0f};
  std::vector<PosedScan> scans = {
      {Pose2D(0, 0, 0), scan}, {Pose2D(1e5, -1e5, 0), scan}, {Pose2D(std::nan(""), 0, 0), scan}};
  const DenseMap m = renderMap(scans, 0.05);
  EXPECT_LT(m.width, 100);
  EXPECT_LT(m.height, 100);
}

// 13.1: an odometry jump of 1e5 m (or 1000 m) in one second crashed the node or
// grew its map to 29138 x 6246 cells. It is a fault now: the scan is dropped and
// odometry re-anchored, so the robot neither jumps nor maps at the far end.
TEST(Hardening, AnOdometryJumpIsNeitherMappedNorFollowed) {
  const SyntheticWorld w = room();
  for (double jump : {1000.0, 1e5}) {
    Mapper m(options());
    Rng rng(5);
    Pose2D truth;
    Pose2D odom_offset;
    for (int i = 0; i < 60; ++i) {
      if (i == 30)
        odom_offset = Pose2D(jump, -0.5 * jump, 1.0);  // the driver restarted elsewhere
      const Pose2D odom = odom_offset.compose(truth);
      const Mapper::Outcome out =
          m.addScan(input(w.scan(truth, 360, -kPi, kPi / 180, 0.1, 10.0, 0.01, &rng), 1.0 + 0.2 * i,
                          odom, m.options().scan));
      if (i == 30)
        EXPECT_EQ(out, Mapper::Outcome::kOdomJump) << jump;
      else
        EXPECT_NE(out, Mapper::Outcome::kOdomJump) << jump << " at " << i;
      truth = truth.compose(Pose2D(0.03, 0.0, 0.01));
    }
    // The filter followed the robot, not the jump (the map frame is the start).
    const Pose2D best = m.filter().bestPose();
    EXPECT_NEAR(best.x, truth.x, 0.15) << jump;
    EXPECT_NEAR(best.y, truth.y, 0.15) << jump;
    EXPECT_LT(tiles(m), 4u * 40u) << jump;
    // map->odom takes the raw (jumped) odometry to the filter's pose.
    const Pose2D raw = odom_offset.compose(truth.compose(Pose2D(-0.03, 0.0, -0.01)));
    const Pose2D via_tf = m.mapToOdom().compose(raw);
    EXPECT_NEAR(via_tf.x, best.x, 0.1) << jump;
    // Every scan but the faulty one has a pose, and they stay together.
    const auto traj = m.trajectory();
    EXPECT_EQ(traj.size(), 59u);
    for (size_t k = 1; k < traj.size(); ++k)
      EXPECT_LT(
          std::hypot(traj[k].pose.x - traj[k - 1].pose.x, traj[k].pose.y - traj[k - 1].pose.y), 0.3)
          << jump << " at " << k;
  }
}

// A robot standing still with tracking on kept every gated scan until the next
// update: an hour parked at 10 Hz would have held 36000 scans' points.
TEST(Hardening, AParkedRobotDoesNotPileUpGatedScans) {
  const SyntheticWorld w = room();
  Mapper m(options());
  Rng rng(7);
  const LaserScan s = w.scan(Pose2D(), 360, -kPi, kPi / 180, 0.1, 10.0, 0.01, &rng);
  for (int i = 0; i < 500; ++i) {
    m.addScan(input(s, 1.0 + 0.1 * i, Pose2D(), m.options().scan));
    EXPECT_LE(m.pendingTracks(), 64u);
  }
  EXPECT_EQ(m.filter().scanCount(), 1u);
  EXPECT_EQ(m.trajectory().size(), 500u);
}

// 13.6: map files were written in place, so a kill during ~save_map left a
// truncated PNG. Now a failed write leaves the previous file as it was and no
// temporary behind.
TEST(Hardening, AFailedWriteLeavesThePreviousFile) {
  const std::string dir = ::testing::TempDir();
  const std::string path = dir + "minor_atomic.txt";
  std::string err;
  ASSERT_TRUE(writeFileAtomically(path, "old contents\n", &err)) << err;
  const int status = withFileSizeLimit(64, [&] {
    std::string e;
    return writeFileAtomically(path, std::string(10000, 'x'), &e);
  });
  EXPECT_EQ(status, 1) << "the oversized write must report failure";
  EXPECT_EQ(readFile(path), "old contents\n");
  // Nothing left beside it.
  const std::string listing = dir + "minor_atomic_ls.txt";
  ASSERT_EQ(
      std::system(
          ("ls -a " + dir + " | grep -c 'minor_atomic.txt.tmp' > " + listing + " || true").c_str()),
      0);
  EXPECT_EQ(readFile(listing), "0\n");
}

// 13.10: a failed .yaml write (a full disk) was reported as success.
TEST(Hardening, AMapWhoseYamlCannotBeWrittenIsReportedAsFailed) {
  DenseMap m;
  m.width = m.height = 2;
  m.occupancy = {0, 100, -1, 0};
  const std::string base = ::testing::TempDir() + "minor_full_disk_map";
  // The 2x2 PGM (about 50 bytes) fits, the YAML (about 150) does not.
  const int status = withFileSizeLimit(100, [&] {
    std::string e;
    return saveMapServerFiles(occupancyRows(m), base, SaveThresholds(), &e);
  });
  EXPECT_EQ(status, 1);
}

// 13.10: a '#' or ': ' in map_file broke the YAML's image line.
TEST(Hardening, MapFileNamesThatYamlWouldMisreadAreQuoted) {
  DenseMap m;
  m.width = m.height = 1;
  m.occupancy = {0};
  const std::string base = ::testing::TempDir() + "run #3: \"final\" map";
  std::string err;
  ASSERT_TRUE(saveMapServerFiles(occupancyRows(m), base, SaveThresholds(), &err)) << err;
  const std::string yaml = readFile(base + ".yaml");
  EXPECT_EQ(yaml.substr(0, yaml.find('\n')), "image: \"run #3: \\\"final\\\" map.pgm\"");
}

// 13.6: two writers of one file leave one of their files, whole.
TEST(Hardening, TwoWritersOfOneFileLeaveOneWholeFile) {
  const std::string path = ::testing::TempDir() + "minor_two_writers.txt";
  const std::string a(200000, 'a'), b(300000, 'b');
  std::thread ta([&] {
    std::string e;
    for (int i = 0; i < 20; ++i)
      writeFileAtomically(path, a, &e);
  });
  std::thread tb([&] {
    std::string e;
    for (int i = 0; i < 20; ++i)
      writeFileAtomically(path, b, &e);
  });
  ta.join();
  tb.join();
  const std::string got = readFile(path);
  EXPECT_TRUE(got == a || got == b) << "a file of " << got.size() << " bytes";
}
