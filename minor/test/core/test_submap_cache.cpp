// The cache of the submaps the searches used last.
#include <gtest/gtest.h>

#include <memory>

#include "minor/submap_cache.h"

using namespace minor;

namespace {

std::vector<PosedScan> scansAt(const std::vector<Pose2D>& poses) {
  auto s = std::make_shared<CompactScan>();
  s->hits = {1.0f, 0.0f, 0.0f, 1.0f};
  std::vector<PosedScan> out;
  for (const Pose2D& p : poses)
    out.push_back({p, s});
  return out;
}

}  // namespace

TEST(SubmapCache, SamePosesWithinTheTolerances) {
  const std::vector<Pose2D> a = {Pose2D(0, 0, 0), Pose2D(1, 0, kPi - 0.001)};
  EXPECT_TRUE(samePoses(a, a, 0.01, 0.002));
  EXPECT_TRUE(samePoses(a, {Pose2D(0.005, 0, 0), Pose2D(1, 0, -kPi + 0.0005)}, 0.01, 0.002));
  EXPECT_FALSE(samePoses(a, {Pose2D(0.02, 0, 0), Pose2D(1, 0, kPi - 0.001)}, 0.01, 0.002));
  EXPECT_FALSE(samePoses(a, {Pose2D(0, 0, 0), Pose2D(1, 0, kPi - 0.01)}, 0.01, 0.002));
  EXPECT_FALSE(samePoses(a, {Pose2D(0, 0, 0)}, 0.01, 0.002));
}

// A submap is built once and served again while its scans lie as they did, in
// its own frame: the whole submap moved together is the same submap; one scan
// moved by 2 cm within it has it built again.
TEST(SubmapCache, ServesASubmapUntilItsScansMoveApart) {
  SubmapCache cache(0.05, 25.0);
  const std::vector<Pose2D> poses = {Pose2D(0, 0, 0), Pose2D(0.5, 0, 0.1), Pose2D(1, 0.2, 0.2)};
  bool built = false;
  const CachedSubmap* first = &cache.get(4, scansAt(poses), &built);
  EXPECT_TRUE(built);
  EXPECT_EQ(first->index, 4);
  ASSERT_TRUE(first->match);
  ASSERT_EQ(first->built_from.size(), 3u);
  EXPECT_NEAR(first->built_from[1].x, 0.5, 1e-12);
  EXPECT_EQ(&cache.get(4, scansAt(poses), &built), first);
  EXPECT_FALSE(built);
  std::vector<Pose2D> shifted;
  for (const Pose2D& p : poses)
    shifted.push_back(Pose2D(3, -2, 0.5).compose(p));
  cache.get(4, scansAt(shifted), &built);
  EXPECT_FALSE(built);
  std::vector<Pose2D> bent = poses;
  bent[2].x += 0.005;
  cache.get(4, scansAt(bent), &built);
  EXPECT_FALSE(built);
  bent[2].x += 0.02;
  cache.get(4, scansAt(bent), &built);
  EXPECT_TRUE(built);
  EXPECT_EQ(cache.size(), 1u);
}

// It holds the `capacity` submaps used last, dropping the least recently used.
TEST(SubmapCache, DropsTheLeastRecentlyUsed) {
  SubmapCache cache(0.05, 25.0, 2);
  const auto scans = scansAt({Pose2D(), Pose2D(0.3, 0, 0)});
  bool built = false;
  cache.get(0, scans, &built);
  cache.get(1, scans, &built);
  cache.get(0, scans, &built);  // 0 used last now
  EXPECT_FALSE(built);
  cache.get(2, scans, &built);  // drops 1
  EXPECT_TRUE(built);
  EXPECT_EQ(cache.size(), 2u);
  cache.get(0, scans, &built);
  EXPECT_FALSE(built);
  cache.get(1, scans, &built);
  EXPECT_TRUE(built);
}
