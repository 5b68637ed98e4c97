#include "scan_receiver.h"

#include <vector>

#include <boost/make_shared.hpp>

#include "scan_processor.h"

namespace minor {

namespace {

// Frames take a moment to appear when everything starts at once; complain only
// when they are still missing after this long.
constexpr double kStartupGrace = 3.0;  // s (wall)
// Stamps later than this (2100-01-01) are refused before tf sees them.
constexpr uint32_t kLatestStampSec = 4102444800u;
// The subscriber's own queue: deep, because its callback only hands scans on.
constexpr uint32_t kSubscriberQueue = 100;
// The fallback re-check, for a tf change whose notice was missed, the sweep-end
// grace and the odometry check.
constexpr double kTimerPeriod = 0.25;     // s (wall)
constexpr double kOdomCheckPeriod = 2.0;  // s (wall)

class FunctionCallback : public ros::CallbackInterface {
 public:
  explicit FunctionCallback(std::function<void()> f) : f_(std::move(f)) {}
  CallResult call() override {
    f_();
    return Success;
  }

 private:
  std::function<void()> f_;
};

const char* giveUpText(TfGiveUp why) {
  switch (why) {
    case TfGiveUp::kBeforeTf:
      return "it is older than the oldest tf the node has";
    case TfGiveUp::kTfPassed:
      return "tf moved past it and cannot place it";
    case TfGiveUp::kTooOld:
      return "the data's clock is tf_wait_max_age past its stamp";
    case TfGiveUp::kOverflow:
      return "too many scans were waiting";
  }
  return "";
}

}  // namespace

ScanReceiver::ScanReceiver(ros::NodeHandle nh, tf2_ros::Buffer& tf, const Options& options,
                           BaseFrameCallback on_base_frame)
    : tf_(tf), options_(options), on_base_frame_(std::move(on_base_frame)), wait_(options.wait) {
  wait_.setFrames({options_.base_frame, options_.odom_frame, options_.use_odom});
  nh.setCallbackQueue(&queue_);
  // tf first, so that scans find as much of it as can be had.
  listener_ = std::make_unique<tf2_ros::TransformListener>(tf_, nh, false);
  rate_start_ = ros::WallTime::now();
  sub_ = nh.subscribe<sensor_msgs::LaserScan>(options_.topic, kSubscriberQueue,
                                              [this](const Scan& scan) { onScan(scan); });
  timer_ = nh.createWallTimer(ros::WallDuration(kTimerPeriod), &ScanReceiver::onTimer, this);
  tf_changed_ = tf_._addTransformsChangedListener([this] { onTfChanged(); });
  queue_thread_ = std::make_unique<QueueThread>(&queue_);
}

ScanReceiver::~ScanReceiver() {
  stop();
}

void ScanReceiver::stop() {
  tf_._removeTransformsChangedListener(tf_changed_);
  queue_thread_->stop();
  listener_.reset();
  queue_.removeByID(reinterpret_cast<uint64_t>(this));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopped_ = true;
  }
  ready_cv_.notify_all();
}

bool ScanReceiver::next(Scan* scan) {
  std::unique_lock<std::mutex> lock(mutex_);
  ready_cv_.wait(lock, [this] { return stopped_ || !ready_.empty(); });
  if (stopped_)
    return false;
  *scan = ready_.front();
  ready_.pop_front();
  return true;
}

void ScanReceiver::clearReady() {
  std::lock_guard<std::mutex> lock(mutex_);
  ready_.clear();
}

ReceiverCounts ScanReceiver::counts() {
  std::lock_guard<std::mutex> lock(mutex_);
  const ros::WallTime now = ros::WallTime::now();
  const double window = (now - rate_start_).toSec();
  if (window >= 1.0) {
    counts_.scan_rate = rate_count_ / window;
    rate_count_ = 0;
    rate_start_ = now;
  }
  counts_.tf_wait = wait_.drops();
  counts_.waiting = wait_.size();
  counts_.queued = ready_.size();
  return counts_;
}

std::string ScanReceiver::baseFrame() {
  std::lock_guard<std::mutex> lock(mutex_);
  return wait_.frames().base;
}

ros::Time ScanReceiver::dataNow() const {
  // The newest scan's stamp, but never ahead of the ROS clock (when there is one):
  // a bag played again sets the clock back, a stray stamp does not move it on.
  const ros::Time now = ros::Time::now();
  return now.isZero() || newest_stamp_ < now ? newest_stamp_ : now;
}

void ScanReceiver::onScan(const Scan& scan) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++counts_.received;
  ++rate_count_;
  const uint32_t seq = scan->header.seq;
  // A gap in the sequence numbers is scans lost before they reached us.
  if (have_seq_ && seq > last_seq_ + 1 && seq - last_seq_ < 1000000)
    counts_.lost_upstream += seq - last_seq_ - 1;
  have_seq_ = seq != 0;
  last_seq_ = seq;
  const ros::WallTime wall = ros::WallTime::now();
  checkFrame(*scan, wall);
  // tf2 adds its cache length to a stamp and throws when that leaves ros::Time's
  // range; a stamp far ahead of the data's clock would never be placed either.
  const ros::Time now = ros::Time::now();
  const bool future =
      !now.isZero() && scan->header.stamp > now + ros::Duration(options_.wait.max_age);
  if (scan->header.stamp.sec > kLatestStampSec || future) {
    ++counts_.bad_stamp;
    if ((wall - warned_bad_stamp_).toSec() >= 5.0) {
      warned_bad_stamp_ = wall;
      ROS_WARN("minor: scan stamped %.3f, beyond the clock (%.3f) or year 2100; dropped",
               scan->header.stamp.toSec(), now.toSec());
    }
    return;
  }
  if (paused_) {
    ++counts_.paused;
    return;
  }
  if (first_stamp_.isZero())
    first_stamp_ = scan->header.stamp;
  if (scan->header.stamp > newest_stamp_)
    newest_stamp_ = scan->header.stamp;
  wait_.add(scan);
  release();
}

void ScanReceiver::checkFrame(const sensor_msgs::LaserScan& scan, const ros::WallTime& wall) {
  if (first_scan_wall_.isZero())
    first_scan_wall_ = wall;
  const bool grace_over = (wall - first_scan_wall_).toSec() > kStartupGrace;
  const std::string& base = wait_.frames().base;
  if (!tf_._frameExists(scan.header.frame_id)) {
    if (grace_over)
      ROS_WARN_THROTTLE(5.0, "minor: scan frame '%s' is unknown to tf (no transform to %s)",
                        scan.header.frame_id.c_str(), base.c_str());
  } else if (!base_checked_ && grace_over) {
    // The configured base frame has had its chance: follow the laser's parent.
    base_checked_ = true;
    std::string note;
    if (const auto parent = baseFrameFallback(tf_, base, scan.header.frame_id, &note)) {
      ROS_WARN("minor: %s", note.c_str());
      on_base_frame_(*parent);
      setFrames(*parent, wait_.frames().with_odom);
    }
  }
}

void ScanReceiver::onTfChanged() {
  // Once per transform (on the receive thread, from the listener's callback): one
  // re-check after the message, none while no scan waits.
  if (waiting_ == 0 || check_posted_.exchange(true))
    return;
  queue_.addCallback(boost::make_shared<FunctionCallback>([this] {
                       check_posted_ = false;
                       std::lock_guard<std::mutex> lock(mutex_);
                       release();
                     }),
                     reinterpret_cast<uint64_t>(this));
}

void ScanReceiver::onTimer(const ros::WallTimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  const ros::WallTime now = ros::WallTime::now();
  if (options_.use_odom && odom_decided_ && (now - last_odom_check_).toSec() >= kOdomCheckPeriod) {
    last_odom_check_ = now;
    checkOdometry(false);
  }
  if (!wait_.empty())
    release();
}

void ScanReceiver::checkOdometry(bool startup) {
  // Odometry exists only if odom is above the base in the tree: our own
  // map->odom makes the frame exist without any odometry behind it.
  const TfWaitFrames& f = wait_.frames();
  const bool connected = isAncestor(tf_, options_.odom_frame, f.base);
  if (startup) {
    if (connected) {
      odom_decided_ = odom_seen_ = true;
    } else if (!first_stamp_.isZero() &&
               dataNow() > first_stamp_ + ros::Duration(options_.odom_wait)) {
      odom_decided_ = true;
      ROS_INFO(
          "minor: no odometry after %.1f s of data (%s is not above %s in tf); mapping on "
          "scans alone until there is",
          options_.odom_wait, options_.odom_frame.c_str(), f.base.c_str());
      setFrames(f.base, false);
    }
  } else if (f.with_odom && !connected) {
    ROS_WARN(
        "minor: odometry lost (%s is not above %s in tf); mapping on scans alone until it "
        "is back",
        options_.odom_frame.c_str(), f.base.c_str());
    setFrames(f.base, false);
  } else if (!f.with_odom && connected) {
    ROS_INFO("minor: odometry found (%s -> %s); using it", options_.odom_frame.c_str(),
             f.base.c_str());
    odom_seen_ = true;
    setFrames(f.base, true);
  }
}

void ScanReceiver::setFrames(const std::string& base, bool with_odom) {
  // The scans waiting stay: they are checked against the new frames.
  wait_.setFrames({base, options_.odom_frame, with_odom});
}

void ScanReceiver::release() {
  if (options_.use_odom && !odom_decided_)
    checkOdometry(true);
  std::vector<Scan> ready;
  const TfWaitDrops before = wait_.drops();
  wait_.update(tf_, dataNow(), ros::WallTime::now().toSec(), &ready);
  waiting_ = wait_.size();
  const size_t dropped = wait_.drops().total() - before.total();
  // Scans already on their way when the node started predate its tf, and those that
  // came before any scan could be placed (a replay whose static transforms come a
  // moment after its first scans): normal, said once.
  const bool in_start_window =
      wait_.lastGiveUpStamp() < first_stamp_ + ros::Duration(options_.odom_wait);
  const bool startup =
      in_start_window && (wait_.drops().before_tf == before.before_tf + dropped || !placed_any_);
  if (dropped > 0 && startup) {
    ROS_INFO_ONCE("minor: %zu scan(s) from before the node heard tf dropped (normal at start)",
                  dropped);
  } else if (dropped > 0) {
    const TfWaitFrames& f = wait_.frames();
    ROS_WARN_THROTTLE(5.0, "minor: %zu scan(s) dropped waiting for tf: %s (waiting for %s%s%s)",
                      dropped, giveUpText(wait_.lastGiveUp()), f.base.c_str(),
                      f.with_odom ? " and " : "", f.with_odom ? f.odom.c_str() : "");
  }
  if (ready.empty())
    return;
  placed_any_ = true;
  for (const Scan& scan : ready) {
    ready_.push_back(scan);
    if (ready_.size() > options_.queue_size) {
      ready_.pop_front();
      ++counts_.queue_full;
      ROS_WARN_THROTTLE(10.0,
                        "minor: %zu scans dropped: processing fell behind and the queue of "
                        "scan_queue_size %zu scans was full",
                        counts_.queue_full, options_.queue_size);
    }
  }
  ready_cv_.notify_one();
}

}  // namespace minor
