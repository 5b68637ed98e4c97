// Localization in a fixed map: the mapping filter's motion model and scan
// matcher over particles that carry only a pose, a global search when no pose
// is known or the robot is lost, and a map->odom that moves in small steps.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "minor/global_localizer.h"
#include "minor/laser_scan.h"
#include "minor/localization_quality.h"
#include "minor/motion_model.h"
#include "minor/occupancy_grid.h"
#include "minor/pose2d.h"
#include "minor/pose_hypotheses.h"
#include "minor/scan_matcher.h"
#include "minor/slam_options.h"
#include "minor/thread_pool.h"

namespace minor {

struct LocalizerOptions {
  /// Fewer than mapping needs: the map is fixed and the global search, not the
  /// cloud, recovers from a wrong pose (2 and 4 give the same accuracy on ACES).
  int particles = 2;
  /// As in mapping (SlamOptions): the fit's temperatures and the prior's floor.
  double weight_temperature = 7.0;
  double match_temperature = 7.0;
  double prior_min_xy = 0.1;     // m
  double prior_min_theta = 0.1;  // rad
  double resample_threshold = 0.5;
  /// The filter is updated after this much travel; scans between are tracked
  /// from the best particle.
  double minimum_travel_distance = 0.2;  // m
  double minimum_travel_heading = 0.2;   // rad
  MotionNoise motion;
  ScanMatcherOptions matcher;
  ScanMatcherOptions tracker = trackerDefaults();
  uint64_t seed = 0;
  int threads = 0;
  /// Particles are seeded this wide around a verified or given pose.
  double seed_sigma_xy = 0.05;     // m
  double seed_sigma_theta = 0.03;  // rad
  /// While tracking, map->odom moves at most this much per scan.
  double max_correction_xy = 0.02;      // m
  double max_correction_theta = 0.005;  // rad
  /// While searching (no pose, or lost), one global search per this much travel
  /// (farther apart while they keep failing).
  double search_travel = 0.5;  // m (the same in rad of turn)
  /// Standing still with a place found by a wide margin, the search looks again
  /// at a newer scan this often (s), until `hypotheses.still_searches` agree.
  double still_search_period = 1.0;  // s
  /// The search is handed out as a job (takeSearchRequest) for the caller to run
  /// elsewhere and return (addSearchResult), instead of run inside addScan.
  bool background_search = false;
  GlobalLocalizerOptions global;
  /// The places the searches find, told apart by travel before one is taken.
  HypothesisOptions hypotheses;
  QualityOptions quality;
};

/// The motion model, matcher and temperatures of a mapping configuration.
LocalizerOptions localizerOptions(const SlamOptions& slam);

enum class LocalizerState {
  kSearching,  // no pose yet: global searches until one is verified
  kTracking,   // localized
  kLost,       // the quality stayed bad: still tracked, not trusted, searched for
};

const char* toString(LocalizerState state);

struct LocalizationUpdate {
  LocalizerState state = LocalizerState::kSearching;
  bool has_pose = false;  // tracking or lost
  Pose2D pose;            // the base in the map frame, the filter's estimate
  Pose2D map_to_odom;     // what to publish: moves in small steps while tracking
  /// x, y, theta (row-major): the particles' spread plus the match's own
  /// uncertainty (the inverse curvature of its cost).
  std::array<double, 9> covariance{};
  LocalizationQuality quality;
  bool updated = false;      // the particles were updated at this scan
  bool relocalized = false;  // the pose was (re)seeded at this scan: the one allowed jump
  bool verified = false;     // ... from a place the global searches verified
  bool became_lost = false;
  bool searched = false;  // a global search's result landed at this scan ...
  GlobalResult search;    // ... this one
  int hypotheses = 0;     // places still told apart (while searching or lost)
};

/// A global search to run off the processing thread: its job, and the id its
/// result must come back with.
struct SearchRequest {
  GlobalSearchJob job;
  uint64_t id = 0;
};

class Localizer {
 public:
  /// `map` must outlive the localizer; it is never written.
  Localizer(const OccupancyGrid& map, const LocalizerOptions& options);
  ~Localizer();

  /// The next scan seeds the particles around `pose` (the base in the map frame).
  void setInitialPose(const Pose2D& pose, double sigma_xy = -1.0, double sigma_theta = -1.0);
  /// Forgets the pose: global searches from the next scan on (amcl's global_localization).
  void startGlobalLocalization();

  /// One scan: its points in the base frame, its stamp (s), the odometry pose of
  /// the base at the stamp.
  LocalizationUpdate addScan(const ScanPoints& points, double stamp, const Pose2D& odom);

  /// With `background_search`: the search that addScan asked for, if one waits
  /// (at most one is out at a time).
  std::optional<SearchRequest> takeSearchRequest();
  /// Its result: used at the next scan, carried there by odometry. A result
  /// whose search the localizer no longer waits for (a kidnap, a reset, an
  /// initial pose since) is dropped.
  void addSearchResult(uint64_t id, const GlobalResult& result);
  /// A search is out and its result not back.
  bool searchInFlight() const { return in_flight_ != 0; }

  LocalizerState state() const { return state_; }
  const LocalizerOptions& options() const { return options_; }
  /// The particles' poses and normalised weights.
  std::vector<Pose2D> particlePoses() const;
  std::vector<double> weights() const;
  size_t lostCount() const { return lost_count_; }
  size_t relocalizations() const { return relocalizations_; }
  size_t globalSearches() const { return searches_; }
  /// The places still told apart while searching or lost.
  const PoseHypotheses& hypotheses() const { return hypotheses_; }

 private:
  struct Particle {
    Pose2D pose;
    double log_weight = 0.0;
  };
  void seed(const Pose2D& pose, double sigma_xy, double sigma_theta, uint64_t salt);
  Pose2D updateFilter(const ScanPoints& points, const Pose2D& delta, uint64_t salt);
  Pose2D trackBest(const ScanPoints& points, const Pose2D& delta, double stamp) const;
  MatchPrior motionPrior(const Pose2D& predicted, const Pose2D& delta) const;
  std::array<double, 9> particleCovariance() const;
  /// The inverse curvature of the match cost at `pose`.
  std::array<double, 9> matchCovariance(const ScanPoints& points, const Pose2D& pose) const;
  bool searchDue(const Pose2D& odom, double stamp) const;
  void forgetSearches();

  const OccupancyGrid& map_;
  LocalizerOptions options_;
  std::unique_ptr<ThreadPool> pool_;
  GlobalLocalizer global_;
  LostDetector lost_;
  std::vector<Particle> particles_;
  int best_ = 0;
  LocalizerState state_ = LocalizerState::kSearching;
  std::optional<Pose2D> pending_pose_;
  double pending_sigma_xy_ = 0.0, pending_sigma_theta_ = 0.0;
  Pose2D update_odom_;  // odometry at the last filter update (or seeding)
  std::optional<Pose2D> last_search_odom_;
  double last_search_stamp_ = 0.0;
  PoseHypotheses hypotheses_;
  std::optional<SearchRequest> request_;         // asked for, not taken yet
  uint64_t in_flight_ = 0, next_search_id_ = 1;  // the search out (0: none)
  std::optional<GlobalResult> landed_;           // back, not used yet
  std::optional<Pose2D> map_to_odom_;
  std::array<double, 9> match_covariance_{};
  bool have_match_covariance_ = false;
  size_t failed_searches_ = 0;  // in a row
  size_t scans_ = 0, lost_count_ = 0, relocalizations_ = 0, searches_ = 0;
};

}  // namespace minor
