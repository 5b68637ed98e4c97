// Speed and memory of the ROS-free core on synthetic runs. Each configuration
// runs in a forked child so that its peak RSS is its own.
//
//   benchmark_core [quick | c]
//
// (a) a 360-beam LDS-01 in a furnished room, (b) a 682-beam Hokuyo URG-04LX-like
// laser in an office loop, for 1..100 particles at 1000 iterations, and (c) the
// peak memory of 100 particles after exploring a 100 m x 100 m grid of rooms.
// `benchmark_core c` runs only (c); `benchmark_core quick` is a short smoke run.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "filter_input.h"
#include "minor/particle_filter.h"
#include "synthetic_world.h"

namespace minor {
namespace {

struct Laser {
  int beams;
  double angle_min, increment, range_min, range_max;
};

const Laser kLds01 = {360, -kPi, kPi / 180, 0.12, 3.5};
// URG-04LX as in BreezySLAM's logs: 682 beams over 240 degrees.
const Laser kHokuyo = {682, -2.0944, 4.18879 / 681, 0.02, 4.0};

struct Run {
  std::vector<LaserScan> scans;
  std::vector<Pose2D> odom;
  std::vector<Pose2D> truth;
};

// Follows the waypoints at `step` metres per scan, turning on the spot at each;
// odometry has a 3 % scale error plus jitter, as in the gtests.
Run drive(const SyntheticWorld& w, const Laser& l, const std::vector<Point2D>& waypoints,
          double step, size_t max_scans, uint64_t seed, double odom_noise = 1.0) {
  Run run;
  Rng rng(seed);
  Pose2D truth(waypoints[0].x, waypoints[0].y, 0.0), odom;
  auto record = [&](const Pose2D& motion) {
    if (run.scans.size() >= max_scans)
      return;
    truth = truth.compose(motion);
    const double k = odom_noise;
    odom = odom.compose(Pose2D(motion.x * (1.0 + 0.03 * k) + rng.normal(0.003 * k),
                               rng.normal(0.002 * k),
                               motion.theta * (1.0 + 0.04 * k) + rng.normal(0.004 * k)));
    run.odom.push_back(odom);
    run.truth.push_back(truth);
    run.scans.push_back(
        w.scan(truth, l.beams, l.angle_min, l.increment, l.range_min, l.range_max, 0.01, &rng));
  };
  record(Pose2D());
  for (size_t i = 1; i < waypoints.size() && run.scans.size() < max_scans; ++i) {
    const double dx = waypoints[i].x - truth.x, dy = waypoints[i].y - truth.y;
    // Turn at 0.8 rad/s (0.16 rad per 5 Hz scan), then drive.
    double turn = normalizeAngle(std::atan2(dy, dx) - truth.theta);
    while (std::abs(turn) > 1e-9) {
      const double t = std::clamp(turn, -0.16, 0.16);
      record(Pose2D(0.0, 0.0, t));
      turn -= t;
    }
    for (double left = std::hypot(dx, dy); left > 1e-9; left -= step)
      record(Pose2D(std::min(step, left), 0.0, 0.0));
  }
  return run;
}

// A 9 m x 7 m furnished room, driven around its central table.
Run roomRun(const Laser& l, size_t scans) {
  SyntheticWorld w;
  w.addPolygon({{-4.0, -3.0}, {5.0, -3.0}, {5.0, 4.0}, {-4.0, 4.0}});
  w.addBox(0.5, 0.5, 0.6, 0.4);
  w.addBox(-2.5, 2.5, 0.3, 0.3);
  w.addBox(3.5, -1.8, 0.4, 0.3);
  w.addBox(3.0, 2.7, 0.5, 0.2);
  w.addSegment({-4.0, 1.0}, {-2.8, 1.0});
  std::vector<Point2D> loop;
  for (int lap = 0; lap < 20; ++lap)
    for (const Point2D& p : std::vector<Point2D>{{-2, -1.5}, {3, -1.5}, {3, 2}, {-2, 2}})
      loop.push_back(p);
  return drive(w, l, loop, 0.04, scans, 1);
}

// A grid of n x n rooms of `size` metres with 1.6 m doorways in every wall,
// driven row by row (a serpentine through the doors).
Run roomsRun(const Laser& l, int n, double size, double step, size_t scans,
             double odom_noise = 1.0) {
  SyntheticWorld w;
  const double door = 0.8, extent = n * size;
  for (int k = 0; k <= n; ++k) {
    const double c = k * size;
    for (int r = 0; r < n; ++r) {
      const double lo = r * size, mid = lo + size / 2, hi = lo + size;
      const bool outer = k == 0 || k == n;
      // Walls along x (y = c) and along y (x = c), with a door in each inner span.
      if (outer) {
        w.addSegment({lo, c}, {hi, c});
        w.addSegment({c, lo}, {c, hi});
      } else {
        w.addSegment({lo, c}, {mid - door, c});
        w.addSegment({mid + door, c}, {hi, c});
        w.addSegment({c, lo}, {c, mid - door});
        w.addSegment({c, mid + door}, {c, hi});
      }
    }
  }
  // A pillar in each room gives the matcher something to hold on to along walls;
  // placed differently in each, so that no two rooms look alike (identical rooms
  // let a map fold onto itself and still fit every scan).
  Rng place(7);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      w.addBox((i + 0.2 + 0.25 * place.uniform()) * size, (j + 0.2 + 0.25 * place.uniform()) * size,
               0.1 + 0.2 * place.uniform(), 0.1 + 0.2 * place.uniform());
  std::vector<Point2D> path;
  for (int r = 0; r < n; ++r) {
    const double y = r * size + size / 2;
    const double x0 = size / 2, x1 = extent - size / 2;
    path.push_back({r % 2 ? x1 : x0, y});
    path.push_back({r % 2 ? x0 : x1, y});
  }
  return drive(w, l, path, step, scans, 2, odom_noise);
}

long peakRssKb() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;  // kB on Linux
}

void runFilter(const char* name, const Run& run, int particles, int threads, int iterations) {
  SlamOptions o;
  o.particles = particles;
  o.threads = threads;
  o.seed = 1;
  o.matcher.max_iterations = iterations;
  o.scan.match_point_spacing = o.resolution;  // what the node defaults to
  // For experiments: MINOR_BENCH_TEMPERATURE, MINOR_BENCH_RESAMPLE override the defaults.
  if (const char* t = std::getenv("MINOR_BENCH_TEMPERATURE"))
    o.weight_temperature = std::atof(t);
  if (const char* r = std::getenv("MINOR_BENCH_RESAMPLE"))
    o.resample_threshold = std::atof(r);
  ParticleFilter pf(o);
  const auto t0 = std::chrono::steady_clock::now();
  long iters = 0;
  for (size_t i = 0; i < run.scans.size(); ++i)
    iters += addScan(&pf, run.scans[i], 0.2 * i, run.odom[i]).iterations;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  size_t tiles = 0;
  for (const Particle& p : pf.particles())
    tiles += p.map.tileCount();
  // How far the estimate ends from the truth (the map frame is the start pose).
  const Pose2D truth_end = run.truth.front().between(run.truth.back());
  const Pose2D est_end = pf.bestPose();
  const double end_error = std::hypot(est_end.x - truth_end.x, est_end.y - truth_end.y);
  std::printf(
      "%-34s particles %3d threads %d: %7.1f scans/s  %4.0f it/particle-scan  "
      "peak RSS %6.1f MB  tiles/particle %.0f (%.0f m2)  end error %.2f m\n",
      name, particles, threads, run.scans.size() / s,
      static_cast<double>(iters) / (run.scans.size() * particles), peakRssKb() / 1024.0,
      static_cast<double>(tiles) / particles,
      static_cast<double>(tiles) / particles * kTileCells * o.resolution * o.resolution, end_error);
  std::fflush(stdout);
}

// Runs `fn` in a child process so that the peak RSS it reports is its own.
void isolated(const std::function<void()>& fn) {
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    fn();
    std::fflush(stdout);
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
}

}  // namespace
}  // namespace minor

int main(int argc, char** argv) {
  using namespace minor;
  const bool quick = argc > 1 && std::strcmp(argv[1], "quick") == 0;
  const bool only_c = argc > 1 && std::strcmp(argv[1], "c") == 0;
  const size_t many = quick ? 100 : 500, few = quick ? 30 : 100;
  struct Config {
    int particles, threads;
    size_t scans;
  };
  const Config configs[] = {{1, 1, many}, {1, 2, many}, {10, 2, many}, {30, 2, few}, {100, 2, few}};
  for (const Config& c : configs) {
    if (only_c)
      break;
    isolated([&] {
      runFilter("(a) LDS-01 360 beams, room", roomRun(kLds01, c.scans), c.particles, c.threads,
                1000);
    });
  }
  for (const Config& c : configs) {
    if (only_c)
      break;
    isolated([&] {
      runFilter("(b) URG 682 beams, 4 x 4 rooms", roomsRun(kHokuyo, 4, 8.0, 0.04, c.scans),
                c.particles, c.threads, 1000);
    });
  }
  // (c) 20 x 20 rooms of 5 m (the LDS-01 sees their walls): about 1.9 km of
  // driving, a scan every 0.5 m (the node's travel gate would keep about that),
  // with milder odometry noise: identical rooms alias, and a map folded onto
  // itself would not measure the memory of a 100 m x 100 m one.
  isolated([&] {
    // `benchmark_core c ROOMS SIZE STEP NOISE PARTICLES` varies (c) for experiments.
    auto arg = [&](int i, double d) { return argc > i ? std::atof(argv[i]) : d; };
    runFilter("(c) 100 m x 100 m, LDS-01",
              roomsRun(kLds01, static_cast<int>(arg(2, 20)), arg(3, 5.0), arg(4, 0.5),
                       quick ? 400 : 100000, arg(5, 0.3)),
              static_cast<int>(arg(6, 100)), 2, 1000);
  });
  return 0;
}
