// Loop closure beside the filter: every few updates the newest node is searched
// against the old submaps and, when closures are found, the pose graph optimised
// and the matching grid rebuilt from the optimised poses, on a thread of its own.
// The result changes the filter a fixed number of updates later (apply_delay):
// offline the run waits for it there, live it is applied as soon as it is ready
// after that, so that a live run the machine keeps up with gives the offline map.
#pragma once

#include <array>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "minor/corrected_grid.h"
#include "minor/loop_closer.h"
#include "minor/particle_filter.h"
#include "minor/slam_options.h"

namespace minor {

class LoopBackEnd {
 public:
  /// With `wait`, a result is awaited at its update (offline); without, the
  /// filter never waits for it (live).
  LoopBackEnd(const SlamOptions& options, bool wait);
  ~LoopBackEnd();
  LoopBackEnd(const LoopBackEnd&) = delete;
  LoopBackEnd& operator=(const LoopBackEnd&) = delete;

  /// After the filter's update number `update` (0 for the first scan):
  /// applies a finished search whose time has come, then may start the next.
  /// `information` holds each update's match curvature. True when the filter
  /// was corrected.
  bool afterUpdate(size_t update, ParticleFilter* filter,
                   const std::vector<std::array<double, 9>>& information);

  /// The end of a run: the search in flight is finished and applied, then one
  /// more search of the newest update and an optimisation of the whole graph.
  bool finish(ParticleFilter* filter, const std::vector<std::array<double, 9>>& information);

  /// Forgets every closure; a search in flight is discarded.
  void reset();

  /// The best history as the pose graph has it: the poses of the last
  /// optimisation the filter was not corrected to (it is then only moved where
  /// it stands), later updates carried along rigidly; the filter's own otherwise.
  /// What the map users see and the trajectory are drawn from.
  std::vector<PosedScan> globalHistory(const ParticleFilter& filter) const;

  /// The optimised poses globalHistory() lays over the filter's (empty when the
  /// filter follows the graph): with the closures, what a saved state keeps.
  std::vector<Pose2D> optimizedPoses() const;
  /// Forgets what it had (as reset()) and takes a saved run's closures,
  /// optimised poses and figures; the next search starts from them.
  void restore(const std::vector<LoopClosure>& closures, const std::vector<Pose2D>& optimized,
               const LoopStats& stats);

  LoopStats stats() const;
  std::vector<LoopClosure> closures() const;
  /// Live: searches whose result came later than apply_delay updates.
  size_t late() const;
  /// Scans written into the matching grid for the filter's corrections, all
  /// together (each correction rewrites only where scans moved).
  size_t rewrittenScans() const;

  /// Live: a search's result is due (its apply_delay updates have passed) and
  /// not ready. The filter must not be updated until it is (the Mapper holds
  /// the scans back): the result then lands at the update it was due, exactly
  /// where an offline run applies it, whatever the machine's speed.
  bool waiting() const;
  /// A result is due and not applied yet (ready or not): afterUpdate() at the
  /// same update applies it once it is ready.
  bool resultDue() const;
  /// Blocks until waiting() is false.
  void awaitResult();
  /// For tests: the worker sleeps this long (s) before handing each result
  /// over, as on a loaded machine.
  void delayResults(double seconds);

 private:
  struct Job {
    size_t update = 0;
    unsigned generation = 0;
    std::vector<LoopNode> nodes;
    std::vector<LoopClosure> closures;
    bool final = false;  // optimise even without new closures
  };
  struct Outcome {
    size_t update = 0;
    unsigned generation = 0;
    std::vector<LoopClosure> closures;
    LoopStats stats;
    bool optimized = false;  // `poses` holds the optimised graph
    bool correct = false;    // the filter should adopt `poses` and `grid`
    std::vector<Pose2D> poses;
    OccupancyGrid grid;
    size_t rewritten = 0;  // scans written into `grid` for it
  };

  std::vector<LoopNode> snapshot(const ParticleFilter& filter,
                                 const std::vector<std::array<double, 9>>& information) const;
  Outcome run(const Job& job);
  bool apply(const Outcome& outcome, ParticleFilter* filter);
  void workerLoop();

  SlamOptions options_;
  bool wait_;
  LoopCloser closer_;        // the worker's own
  CorrectedGrid corrected_;  // the worker's own: the matching grid of the last correction
  unsigned corrected_generation_ = 0;

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<Job> job_;          // waiting for the worker
  std::optional<Outcome> outcome_;  // waiting to be applied
  bool busy_ = false, stop_ = false;
  std::optional<size_t> in_flight_;  // the update of the search not applied yet
  bool overdue_ = false;             // its result was due and not ready (live)
  double result_delay_ = 0.0;        // s, see delayResults()
  unsigned generation_ = 0;
  std::vector<LoopClosure> closures_;
  std::vector<Pose2D> optimized_;  // see globalHistory()
  LoopStats stats_;
  size_t late_ = 0;
  size_t rewritten_ = 0;  // see rewrittenScans()
  std::thread worker_;
};

}  // namespace minor
