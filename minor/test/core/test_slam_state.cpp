// The saved state: what a run saves comes back field for field, and a damaged
// file is refused with a message, leaving what it was loaded into as it was.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "minor/mapper.h"
#include "minor/slam_option_fields.h"
#include "minor/slam_state.h"
#include "minor/state_file.h"
#include "room_laps.h"

using namespace minor;

namespace {

void expectSamePose(const Pose2D& a, const Pose2D& b, const std::string& what) {
  EXPECT_EQ(a.x, b.x) << what;
  EXPECT_EQ(a.y, b.y) << what;
  EXPECT_EQ(a.theta, b.theta) << what;
}

void expectSamePose(const std::optional<Pose2D>& a, const std::optional<Pose2D>& b,
                    const std::string& what) {
  ASSERT_EQ(a.has_value(), b.has_value()) << what;
  if (a)
    expectSamePose(*a, *b, what);
}

void expectSameGrid(const OccupancyGrid& a, const OccupancyGrid& b) {
  EXPECT_EQ(a.resolution(), b.resolution());
  EXPECT_EQ(a.tileCount(), b.tileCount());
  int x0, y0, x1, y1;
  ASSERT_TRUE(a.bounds(&x0, &y0, &x1, &y1));
  size_t observed = 0, differ = 0;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      observed += a.observed(x, y);
      differ += a.observed(x, y) != b.observed(x, y) || a.value(x, y) != b.value(x, y);
      if ((x & 3) == 0 && (y & 3) == 0)
        differ += a.coarseValue(x >> 2, y >> 2) != b.coarseValue(x >> 2, y >> 2);
    }
  EXPECT_GT(observed, 1000U);
  EXPECT_EQ(differ, 0U);
}

// Every field of two states, exactly.
void expectSameState(const SlamState& a, const SlamState& b) {
  EXPECT_EQ(optionTexts(a.options), optionTexts(b.options));
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (size_t i = 0; i < a.nodes.size(); ++i) {
    const LoopNode &n = a.nodes[i], &m = b.nodes[i];
    EXPECT_EQ(n.stamp, m.stamp);
    expectSamePose(n.pose, m.pose, "node " + std::to_string(i));
    EXPECT_EQ(n.information, m.information);
    ASSERT_EQ(n.scan != nullptr, m.scan != nullptr);
    if (n.scan) {
      EXPECT_EQ(n.scan->origin_x, m.scan->origin_x);
      EXPECT_EQ(n.scan->origin_y, m.scan->origin_y);
      EXPECT_EQ(n.scan->hits, m.scan->hits);
      EXPECT_EQ(n.scan->clears, m.scan->clears);
    }
  }
  ASSERT_EQ(a.closures.size(), b.closures.size());
  for (size_t i = 0; i < a.closures.size(); ++i) {
    const LoopClosure &c = a.closures[i], &d = b.closures[i];
    EXPECT_EQ(c.from, d.from);
    EXPECT_EQ(c.to, d.to);
    expectSamePose(c.measurement, d.measurement, "closure");
    EXPECT_TRUE(c.information == d.information);
    EXPECT_EQ(c.score, d.score);
    EXPECT_EQ(c.overlap, d.overlap);
    EXPECT_EQ(c.enabled, d.enabled);
    EXPECT_EQ(c.residual, d.residual);
    EXPECT_EQ(c.partial, d.partial);
  }
  ASSERT_EQ(a.optimized.size(), b.optimized.size());
  for (size_t i = 0; i < a.optimized.size(); ++i)
    expectSamePose(a.optimized[i], b.optimized[i], "optimised");
  EXPECT_EQ(a.loop_stats.searches, b.loop_stats.searches);
  EXPECT_EQ(a.loop_stats.accepted, b.loop_stats.accepted);
  EXPECT_EQ(a.loop_stats.submaps_built, b.loop_stats.submaps_built);
  EXPECT_EQ(a.loop_stats.max_residual, b.loop_stats.max_residual);
  EXPECT_EQ(a.loop_stats.disagree, b.loop_stats.disagree);
  expectSameGrid(a.grid, b.grid);
  expectSamePose(a.last_motion, b.last_motion, "last motion");
  expectSamePose(a.filter_odom, b.filter_odom, "filter odom");
  EXPECT_EQ(a.filter_stamp, b.filter_stamp);
  EXPECT_EQ(a.filter_interval, b.filter_interval);
  ASSERT_EQ(a.scans.size(), b.scans.size());
  for (size_t i = 0; i < a.scans.size(); ++i) {
    EXPECT_EQ(a.scans[i].stamp, b.scans[i].stamp);
    expectSamePose(a.scans[i].odom, b.scans[i].odom, "scan odom");
    EXPECT_EQ(a.scans[i].updated, b.scans[i].updated);
  }
  ASSERT_EQ(a.tracked.size(), b.tracked.size());
  for (size_t i = 0; i < a.tracked.size(); ++i) {
    EXPECT_EQ(a.tracked[i].stamp, b.tracked[i].stamp);
    expectSamePose(a.tracked[i].motion, b.tracked[i].motion, "tracked");
  }
  expectSamePose(a.map_to_odom, b.map_to_odom, "map_to_odom");
  expectSamePose(a.last_update_odom, b.last_update_odom, "last update odom");
  expectSamePose(a.last_update_raw_odom, b.last_update_raw_odom, "last update raw odom");
  expectSamePose(a.last_raw_odom, b.last_raw_odom, "last raw odom");
  EXPECT_EQ(a.last_stamp, b.last_stamp);
  expectSamePose(a.odom_fix, b.odom_fix, "odom fix");
  EXPECT_EQ(a.odom_fixed, b.odom_fixed);
}

// A lap and a half of the room: closures, gated and tracked scans, all of it.
const SlamState& mappedState() {
  static const SlamState state = [] {
    SlamOptions o = roomLapsOptions();
    o.seed = 3;
    o.resolution = 0.04;  // not the default, so that a lost field shows
    Mapper m(o);
    std::vector<RoomStep> steps = roomLaps(2, o.scan);
    steps.resize(steps.size() * 3 / 4);
    for (RoomStep& s : steps)
      m.addScan(std::move(s.input));
    return m.captureState();
  }();
  return state;
}

struct TempDir {
  TempDir() {
    char buf[] = "/tmp/minor_slam_state_XXXXXX";
    path = mkdtemp(buf) ? buf : "";
  }
  ~TempDir() {
    for (const std::string& f : files)
      std::remove(f.c_str());
    rmdir(path.c_str());
  }
  std::string file(const std::string& name) {
    files.push_back(path + "/" + name);
    return files.back();
  }
  std::string path;
  std::vector<std::string> files;
};

std::string readBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << bytes;
}

}  // namespace

TEST(SlamState, AMappedRunHasEverythingToSave) {
  const SlamState& s = mappedState();
  EXPECT_GT(s.nodes.size(), 50U);
  EXPECT_GT(s.scans.size(), s.nodes.size());
  EXPECT_FALSE(s.tracked.empty());
  EXPECT_GT(s.loop_stats.searches, 0U);
  EXPECT_FALSE(s.closures.empty());
  EXPECT_EQ(s.grid.resolution(), 0.04);
}

TEST(SlamState, ASavedStateRoundTripsExactly) {
  TempDir dir;
  const std::string path = dir.file("run.state");
  std::string error;
  ASSERT_TRUE(saveStateFile(mappedState(), path, &error)) << error;
  SlamState loaded;
  ASSERT_TRUE(loadStateFile(path, &loaded, &error)) << error;
  expectSameState(mappedState(), loaded);
  EXPECT_TRUE(loaded.unread_options.empty());
  // And the same bytes once more: nothing depends on where it was loaded.
  EXPECT_EQ(encodeState(loaded), encodeState(mappedState()));
}

TEST(SlamState, DamagedFilesAreRefusedAndLeaveTheTargetAsItWas) {
  TempDir dir;
  const std::string path = dir.file("run.state");
  std::string error;
  ASSERT_TRUE(saveStateFile(mappedState(), path, &error)) << error;
  const std::string good = readBytes(path);

  // The target holds a state already: a failed load must not touch it.
  SlamState target;
  ASSERT_TRUE(loadStateFile(path, &target, &error));
  const std::string before = encodeState(target);

  const std::string bad = dir.file("bad.state");
  auto refused = [&](const std::string& bytes, const std::string& expect) {
    writeBytes(bad, bytes);
    std::string why;
    EXPECT_FALSE(loadStateFile(bad, &target, &why));
    EXPECT_NE(why.find(expect), std::string::npos) << why;
    EXPECT_EQ(encodeState(target), before);
  };
  refused(good.substr(0, good.size() / 2), "truncated");
  refused(good.substr(0, good.size() - 1), "truncated");
  refused(good.substr(0, 5), "not a minor state file");
  std::string other = good;
  other[kStateMagicSize] = 2;
  refused(other, "version 2");
  // One byte flipped anywhere (a sample of positions, the header and the
  // checksum in full).
  const size_t step = std::max<size_t>(1, good.size() / 400);
  for (size_t i = 0; i < good.size(); i += (i < 32 || i + 8 > good.size()) ? 1 : step) {
    std::string flipped = good;
    flipped[i] = static_cast<char>(flipped[i] ^ 0x10);
    writeBytes(bad, flipped);
    std::string why;
    EXPECT_FALSE(loadStateFile(bad, &target, &why)) << "byte " << i;
    EXPECT_FALSE(why.empty());
  }
  EXPECT_EQ(encodeState(target), before);
}

TEST(SlamState, APayloadThatDisagreesWithItselfIsRefused) {
  SlamState s = mappedState();
  s.closures[0].to = static_cast<int>(s.nodes.size()) + 5;
  SlamState out;
  std::string error;
  EXPECT_FALSE(decodeState(encodeState(s), &out, &error));
  EXPECT_NE(error.find("closure"), std::string::npos) << error;

  s = mappedState();
  s.scans.pop_back();
  while (!s.scans.back().updated)
    s.scans.pop_back();
  s.scans.pop_back();  // one updated scan fewer than nodes
  EXPECT_FALSE(decodeState(encodeState(s), &out, &error));
  EXPECT_NE(error.find("nodes"), std::string::npos) << error;

  s = mappedState();
  s.options.resolution = 0.05;  // the grid says 0.04
  EXPECT_FALSE(decodeState(encodeState(s), &out, &error));
  EXPECT_NE(error.find("resolution"), std::string::npos) << error;
  EXPECT_TRUE(out.nodes.empty());

  SlamState empty;
  EXPECT_FALSE(saveStateFile(empty, "/tmp/never-written.state", &error));
  EXPECT_NE(error.find("nothing mapped"), std::string::npos) << error;
}

TEST(SlamState, ResumingWithOtherOptionsIsRefusedOrListed) {
  const SlamOptions saved = mappedState().options;
  SlamOptions now = saved;
  std::vector<std::string> differences;
  std::string error;
  EXPECT_TRUE(checkResumeOptions(saved, now, &differences, &error));
  EXPECT_TRUE(differences.empty());

  now.threads = saved.threads + 3;  // the machine's business
  now.particles = saved.particles + 6;
  now.loop.min_score = 0.7;
  EXPECT_TRUE(checkResumeOptions(saved, now, &differences, &error));
  ASSERT_EQ(differences.size(), 2U);
  EXPECT_EQ(differences[0], "particles: saved 4, now 10");
  EXPECT_EQ(differences[1], "loop.min_score: saved 0.55, now 0.7");

  now.resolution = 0.05;
  EXPECT_FALSE(checkResumeOptions(saved, now, &differences, &error));
  EXPECT_NE(error.find("resolution 0.04"), std::string::npos) << error;

  // The mapper refuses it too, and keeps what it had.
  Mapper m(now);
  std::vector<RoomStep> steps = roomLaps(1, now.scan);
  for (size_t i = 0; i < 40; ++i)
    m.addScan(steps[i].input);
  const size_t updates = m.filter().scanCount();
  EXPECT_FALSE(m.restore(mappedState(), std::nullopt, nullptr, &error));
  EXPECT_EQ(m.filter().scanCount(), updates);
  EXPECT_FALSE(m.resumeReport().resumed);
}

TEST(SlamState, EveryOptionIsWrittenAndReadBack) {
  // Each field set to a value of its own: one left out of forEachOption, or
  // read into the wrong field, shows.
  SlamOptions o;
  int k = 0;
  forEachOption(o, [&](const std::string&, auto& v) {
    using T = std::decay_t<decltype(v)>;
    ++k;
    if constexpr (std::is_same_v<T, bool>)
      v = (k % 2) == 0;
    else if constexpr (std::is_same_v<T, double>)
      v = 0.001 * k + 1.0 / 3.0;
    else
      v = static_cast<T>(1000 + k);
  });
  SlamOptions back;
  std::vector<std::string> unknown;
  setOptionTexts(optionTexts(o), &back, &unknown);
  EXPECT_TRUE(unknown.empty());
  EXPECT_EQ(optionTexts(back), optionTexts(o));
  EXPECT_EQ(back.loop.match_temperature, o.loop.match_temperature);
  EXPECT_EQ(back.tracker.coarse_point_stride, o.tracker.coarse_point_stride);
  EXPECT_EQ(back.seed, o.seed);
  // A name this build does not know is reported, not fatal.
  setOptionTexts({{"future.option", "1"}, {"particles", "x"}}, &back, &unknown);
  EXPECT_EQ(unknown.size(), 2U);
}
