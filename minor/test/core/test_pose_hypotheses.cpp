// The places the global search proposes are kept side by side and told apart
// by travel: in a row of alike offices no pose is given until the one feature
// that tells them apart is seen, and then it is the right one; standing still,
// a unique place is taken without travel and one of two identical rooms never;
// a search run elsewhere lands at a later scan, carried there by odometry.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>

#include "localization_world.h"
#include "minor/localizer.h"
#include "minor/pose_hypotheses.h"

namespace minor {

namespace {

LocalizerOptions testOptions() {
  LocalizerOptions o;
  o.particles = 4;
  o.threads = 2;
  o.minimum_travel_distance = 0.1;
  o.minimum_travel_heading = 0.1;
  return o;
}

void debugPrint(const LocalizationUpdate& u, const Localizer& loc) {
  if (!getenv("LOC_DEBUG") || !u.searched)
    return;
  printf("search %s fit %.3f coarse %.3f second %.3f cands", toString(u.search.status),
         u.search.score, u.search.coarse_best, u.search.coarse_second);
  for (const auto& c : u.search.candidates)
    printf(" (%.2f %.2f %.2f c%.3f f%.3f)", c.pose.x, c.pose.y, c.pose.theta, c.coarse_score,
           c.fit);
  printf(" | hyps %d:", u.hypotheses);
  for (const PoseHypothesis& h : loc.hypotheses().hypotheses())
    printf(" [%.2f %.2f tr %.2f st %d s%d still%d sh %.2f b%d m%d]", h.pose.x, h.pose.y, h.travel,
           h.steps, h.searches, h.still_searches, h.share, h.behind, h.misses);
  printf("\n");
}

double distance(const Pose2D& a, const Pose2D& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

// Three identical rooms side by side; the middle one alone has a shelf along
// the far end of its top wall.
struct Offices {
  Room rooms = makeRooms(3);
  static constexpr double kOffice = 12.0;  // the middle room's origin
  Offices() {
    rooms.world.addBox(kOffice + 4.0, 3.7, 0.9, 0.25);
    rooms.boxes.push_back({kOffice + 4.0, 3.7, 0.9, 0.25});
  }
};

// A short-sighted laser (3 m), so that the shelf comes into view only after
// more than `verify_travel` along the path.
constexpr double kRange = 3.0;

ScanPoints shortScanAt(const SyntheticWorld& w, const Pose2D& pose, Rng* rng) {
  ScanOptions so;
  so.no_return_clear_range = 1.0;
  so.match_point_spacing = 0.05;
  ScanPoints pts;
  convertScan(w.scan(pose, 360, -kPi, kPi / 180, 0.12, kRange, 0.01, rng), LaserMount(), so, &pts);
  return pts;
}

// In the middle room, along y = 1.9 from its left part to the shelf's end.
std::vector<Pose2D> officePath() {
  std::vector<Pose2D> path;
  for (double x = Offices::kOffice - 1.8; x < Offices::kOffice + 4.3; x += 0.05)
    path.emplace_back(x, 1.9, 0.0);
  return path;
}

// Whether the shelf is in range of a robot at `p` (its nearest point).
bool shelfInRange(const Pose2D& p) {
  const double sx = std::clamp(p.x, Offices::kOffice + 3.1, Offices::kOffice + 4.9);
  return std::hypot(sx - p.x, 3.45 - p.y) < kRange;
}

}  // namespace

TEST(PoseHypotheses, InARowOfAlikeOfficesNoPoseUntilTheFeatureIsSeenThenTheRightOne) {
  const Offices offices;
  const OccupancyGrid map = mapFromTruth(offices.rooms);
  Localizer loc(map, testOptions());
  Rng rng(21);
  double stamp = 0.0;
  Pose2D odom(2.0, 1.0, 0.5);
  Pose2D last;
  bool first = true, localized = false, saw_several = false;
  double travelled_unseen = 0.0;
  for (const Pose2D& truth : officePath()) {
    if (!first)
      odom = odom.compose(last.between(truth));
    first = false;
    last = truth;
    const LocalizationUpdate u =
        loc.addScan(shortScanAt(offices.rooms.world, truth, &rng), stamp += 0.1, odom);
    debugPrint(u, loc);
    travelled_unseen += shelfInRange(truth) ? 0.0 : 0.05;
    saw_several = saw_several || u.hypotheses > 1;
    if (!shelfInRange(truth)) {
      EXPECT_FALSE(u.has_pose) << "a pose at x = " << truth.x << " before the shelf was in range";
    }
    if (u.has_pose) {
      localized = true;
      EXPECT_LT(distance(u.pose, truth), 0.1) << "at x = " << truth.x << ": the wrong office";
    }
  }
  // The test means something only if the shelf stays out of view for longer
  // than the travel that verifies a place.
  EXPECT_GT(travelled_unseen, testOptions().hypotheses.verify_travel);
  EXPECT_TRUE(saw_several) << "the alike offices were never kept side by side";
  EXPECT_TRUE(localized) << "never localized, although the shelf was seen";
  EXPECT_EQ(loc.relocalizations(), 0u);
}

TEST(PoseHypotheses, StandingStillInAUniqueRoomItIsLocalizedWithoutTravel) {
  const Room room = makeRooms(1);
  const OccupancyGrid map = mapFromTruth(room);
  Localizer loc(map, testOptions());
  Rng rng(5);
  const Pose2D truth(-1.5, -1.5, 0.4), odom(3.0, 2.0, -1.0);
  std::optional<double> localized_at;
  for (int k = 0; k < 60; ++k) {
    const double stamp = 0.1 * k;
    const LocalizationUpdate u = loc.addScan(scanAt(room.world, truth, &rng), stamp, odom);
    debugPrint(u, loc);
    if (u.has_pose && !localized_at) {
      localized_at = stamp;
      EXPECT_LT(distance(u.pose, truth), 0.05);
      EXPECT_LT(std::abs(normalizeAngle(u.pose.theta - truth.theta)), 0.03);
    }
  }
  ASSERT_TRUE(localized_at) << "not localized in " << loc.globalSearches() << " searches";
  // The searches look again once a `still_search_period`.
  EXPECT_LE(
      *localized_at,
      testOptions().still_search_period * (testOptions().hypotheses.still_searches - 1) + 0.5);
}

TEST(PoseHypotheses, StandingStillInOneOfTwoIdenticalRoomsItIsNeverLocalized) {
  const Room rooms = makeRooms(2);
  const OccupancyGrid map = mapFromTruth(rooms);
  Localizer loc(map, testOptions());
  Rng rng(6);
  const Pose2D truth(12.0 - 1.5, -1.5, 0.4);
  for (int k = 0; k < 60; ++k) {
    const LocalizationUpdate u = loc.addScan(scanAt(rooms.world, truth, &rng), 0.1 * k, Pose2D());
    EXPECT_FALSE(u.has_pose) << k;
  }
  EXPECT_GE(loc.globalSearches(), 1u);
}

TEST(PoseHypotheses, AHypothesisThatStopsFittingIsDropped) {
  const Room room = makeRooms(1);
  const OccupancyGrid map = mapFromTruth(room);
  LocalizerOptions lo = testOptions();
  PoseHypotheses h(map, lo.hypotheses, lo.matcher, lo.motion, lo.prior_min_xy, lo.prior_min_theta,
                   lo.match_temperature);
  // Two proposals at the first scan: the truth, and a place 2 m off turned half round.
  const Pose2D start(-2.0, -1.5, 0.0);
  GlobalResult r;
  r.status = GlobalResult::Status::kAmbiguous;
  r.candidates = {{start, 0.9, 0.9}, {Pose2D(1.5, 2.0, 3.0), 0.9, 0.8}};
  r.odom = start;  // odometry is the truth here
  Rng rng(3);
  h.addSearch(r, scanAt(room.world, start, &rng).match, start, 1);
  ASSERT_EQ(h.hypotheses().size(), 2u);
  for (int k = 0; k < 60; ++k) {
    const Pose2D truth(start.x + 0.05 * k, start.y, 0.0);
    h.addScan(scanAt(room.world, truth, &rng).match, truth, 100 + k);
  }
  ASSERT_EQ(h.hypotheses().size(), 1u);
  EXPECT_EQ(h.dropped(), 1u);
  EXPECT_LT(distance(h.hypotheses()[0].pose, Pose2D(start.x + 0.05 * 59, start.y, 0.0)), 0.05);
  // Found by one search only: not verified yet, however far it went.
  EXPECT_FALSE(h.verified(Pose2D()));
}

TEST(PoseHypotheses, ASearchRunElsewhereLandsLaterCarriedByOdometry) {
  const Room room = makeRooms(1);
  const OccupancyGrid map = mapFromTruth(room);
  LocalizerOptions o = testOptions();
  o.background_search = true;
  Localizer loc(map, o);
  Rng rng(12);
  double stamp = 0.0;
  // Searches come back 5 scans after they were asked for.
  std::deque<std::pair<int, SearchRequest>> out;
  std::optional<Pose2D> first_pose;
  Pose2D first_truth;
  size_t asked = 0;
  for (int k = 0; k < 120; ++k) {
    const Pose2D truth(-2.5 + 0.05 * k, -1.5, 0.1);
    while (!out.empty() && out.front().first + 5 <= k) {
      loc.addSearchResult(out.front().second.id, out.front().second.job.run());
      out.pop_front();
    }
    const LocalizationUpdate u = loc.addScan(scanAt(room.world, truth, &rng), stamp += 0.1, truth);
    debugPrint(u, loc);
    if (std::optional<SearchRequest> r = loc.takeSearchRequest()) {
      EXPECT_TRUE(out.empty()) << "two searches out at once";
      out.emplace_back(k, std::move(*r));
      ++asked;
    }
    if (u.has_pose && !first_pose) {
      first_pose = u.pose;
      first_truth = truth;
    }
  }
  ASSERT_TRUE(first_pose) << asked << " searches asked for, none verified";
  EXPECT_LT(distance(*first_pose, first_truth), 0.05);
  EXPECT_EQ(loc.globalSearches(), asked - out.size());
}

TEST(PoseHypotheses, AResultOfASearchNoLongerAwaitedIsDropped) {
  const Room room = makeRooms(1);
  const OccupancyGrid map = mapFromTruth(room);
  LocalizerOptions o = testOptions();
  o.background_search = true;
  Localizer loc(map, o);
  Rng rng(13);
  const Pose2D truth(-1.5, -1.5, 0.4);
  loc.addScan(scanAt(room.world, truth, &rng), 0.1, Pose2D());
  std::optional<SearchRequest> r = loc.takeSearchRequest();
  ASSERT_TRUE(r);
  EXPECT_TRUE(loc.searchInFlight());
  // Asked to start over before the result is back: the old one is stale.
  loc.startGlobalLocalization();
  EXPECT_FALSE(loc.searchInFlight());
  loc.addSearchResult(r->id, r->job.run());
  const LocalizationUpdate u = loc.addScan(scanAt(room.world, truth, &rng), 0.2, Pose2D());
  EXPECT_FALSE(u.searched);
  EXPECT_EQ(loc.globalSearches(), 0u);
  // A new search is asked for instead.
  const std::optional<SearchRequest> again = loc.takeSearchRequest();
  ASSERT_TRUE(again);
  EXPECT_NE(again->id, r->id);
}

}  // namespace minor
