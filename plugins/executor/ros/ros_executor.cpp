// Flies a real UAV through ROS: streams position setpoints (MAVROS' convention by default) at a
// fixed rate from configure() to the end, follows a path waypoint by waypoint against the pose
// topic, and takes the first depth cloud stamped after arrival, put in the world with tf2 at the
// cloud's stamp. It reports only what the topics say: the estimated pose, never a true one.
//
// Safety: the workspace box is a geofence checked before a path's first setpoint is sent; a
// silent pose topic, a waypoint not reached in time, a missing cloud or a stop request (Ctrl-C)
// make it hold where the UAV is (it keeps streaming that hold setpoint) and end the step with a
// status the mission writes. Arming and offboard mode stay with the pilot (docs/real-uav.md).
#include <ros/callback_queue.h>
#include <rosbag/bag.h>
#include <spdlog/spdlog.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <atomic>
#include <boost/make_shared.hpp>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include "ros_bridge.hpp"
#include "vantage/context.hpp"
#include "vantage/errors.hpp"
#include "vantage/roles/executor.hpp"

namespace vantage::executor {

namespace rb = ros_bridge;

class RosUav : public Executor {
 public:
  static void declareParameters(ParamBinder<RosUav>& p) {
    p.add("master_uri", &RosUav::master_uri_, "ROS master, e.g. http://localhost:11311 (empty: ROS_MASTER_URI)");
    p.add("setpoint_topic", &RosUav::setpoint_topic_, "geometry_msgs/PoseStamped position setpoints (ENU)");
    p.add("pose_topic", &RosUav::pose_topic_, "geometry_msgs/PoseStamped estimated pose of the body (ENU)");
    p.add("cloud_topic", &RosUav::cloud_topic_, "sensor_msgs/PointCloud2 of the depth camera");
    p.add("frame_id", &RosUav::frame_id_, "world frame of setpoints, poses and tf lookups");
    p.add("setpoint_rate_hz", &RosUav::rate_hz_, "setpoint stream rate (PX4 leaves offboard mode below 2 Hz)")
        .range(2, 500)
        .withUnit("Hz");
    p.add("position_tolerance_m", &RosUav::pos_tol_m_, "a waypoint is reached within this distance")
        .range(0.001, 5)
        .withUnit("m");
    p.add("yaw_tolerance_deg", &RosUav::yaw_tol_deg_, "... and this heading error").range(0.01, 180).withUnit("deg");
    p.add("settle_s", &RosUav::settle_s_, "... held for this long").range(0, 60).withUnit("s");
    p.add("waypoint_timeout_s", &RosUav::waypoint_timeout_s_, "a waypoint not reached in this time aborts the step")
        .range(0.1, 3600)
        .withUnit("s");
    p.add("pose_timeout_s", &RosUav::pose_timeout_s_, "no pose message for this long aborts the step")
        .range(0.01, 60)
        .withUnit("s");
    p.add("cloud_timeout_s", &RosUav::cloud_timeout_s_, "no cloud this long after arrival aborts the step")
        .range(0.1, 600)
        .withUnit("s");
    p.add("connect_timeout_s", &RosUav::connect_timeout_s_, "wait this long for the master and the first pose")
        .range(0.1, 600)
        .withUnit("s");
    p.add("extrinsics", &RosUav::extrinsics_,
          "camera pose: tf (frame_id -> the cloud's frame at its stamp) or config (the pose topic and the "
          "view's tilt, camera at the body origin)")
        .oneOf({"tf", "config"});
    p.add("help_clouds", &RosUav::help_, "capture a help cloud at every intermediate waypoint");
    p.add("positioning", &RosUav::positioning_,
          "the pose estimate's error, for robust scoring: gps (3 cm, 1 deg), mocap (1 mm, 0.1 deg), none, custom")
        .oneOf({"gps", "mocap", "none", "custom"});
    p.add("position_sigma_m", &RosUav::custom_position_sigma_m_, "position error (custom)").range(0, 10).withUnit("m");
    p.add("yaw_sigma_deg", &RosUav::custom_yaw_sigma_deg_, "yaw error (custom)").range(0, 180).withUnit("deg");
    p.add("bag", &RosUav::bag_path_,
          "record setpoints, poses and clouds to this rosbag (empty: none); written as <bag>.active and "
          "renamed when the mission ends");
  }

  ~RosUav() override {
    streaming_ = false;
    if (stream_thread_.joinable()) stream_thread_.join();
    if (spinner_) spinner_->stop();
    {
      std::lock_guard<std::mutex> lock(bag_mutex_);
      bag_open_ = false;
    }
    bag_cv_.notify_one();
    if (bag_thread_.joinable()) bag_thread_.join();  // writes what is queued, then returns
    if (bag_) {
      bag_->close();
      std::error_code ec;
      std::filesystem::rename(bag_path_ + ".active", bag_path_, ec);
      if (ec) spdlog::error("ros: could not rename {}.active to {}: {}", bag_path_, bag_path_, ec.message());
    }
  }

  void configure(const PlanningContext& ctx, const sim::Scene*) override {
    ctx_ = &ctx;
    pose_error_ = positioningPreset(positioning_, custom_position_sigma_m_, custom_yaw_sigma_deg_);
    if (master_uri_.empty() && !std::getenv("ROS_MASTER_URI"))
      throw PluginError("ros: no ROS master named: set ROS_MASTER_URI or executor.master_uri");
    rb::initOnce("vantage", master_uri_);
    rb::waitForMaster(connect_timeout_s_);
    nh_ = std::make_unique<ros::NodeHandle>();
    nh_->setCallbackQueue(&queue_);
    if (!bag_path_.empty()) {
      bag_ = std::make_unique<rosbag::Bag>();
      try {
        bag_->open(bag_path_ + ".active", rosbag::bagmode::Write);
      } catch (const rosbag::BagException& e) {
        throw IoError(bag_path_ + ".active: cannot write the rosbag: " + e.what());
      }
      bag_open_ = true;
      bag_thread_ = std::thread([this] { writeBag(); });
    }
    setpoint_pub_ = nh_->advertise<geometry_msgs::PoseStamped>(setpoint_topic_, 10);
    pose_sub_ = nh_->subscribe(pose_topic_, 50, &RosUav::onPose, this, ros::TransportHints().tcpNoDelay());
    cloud_sub_ = nh_->subscribe(cloud_topic_, 2, &RosUav::onCloud, this);
    if (extrinsics_ == "tf") {
      tf_ = std::make_unique<tf2_ros::Buffer>(ros::Duration(30.0));
      tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_, *nh_, true);
    }
    spinner_ = std::make_unique<ros::AsyncSpinner>(1, &queue_);
    spinner_->start();
    // Nothing is streamed before the UAV's pose is known: the first setpoint holds it there.
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(connect_timeout_s_);
    while (!lastPose()) {
      if (ros::WallTime::now() > end)
        throw IoError("ros: no pose on " + pose_topic_ + " within " + num(connect_timeout_s_) + " s of connecting to " +
                      ros::master::getURI() + " (is MAVROS or vantage ros-sim running?)");
      ros::WallDuration(0.01).sleep();
    }
    holdHere();
    streaming_ = true;
    stream_thread_ = std::thread([this] { streamSetpoints(); });
    spdlog::info("ros: connected to {}; streaming setpoints on {} at {} Hz; UAV at ({:.2f}, {:.2f}, {:.2f})",
                 ros::master::getURI(), setpoint_topic_, rate_hz_, current_.position_m.x(), current_.position_m.y(),
                 current_.position_m.z());
  }

  PoseErrorModel poseErrorModel() const override { return pose_error_; }
  View currentView() const override { return current_; }

  ExecutionResult execute(const std::vector<View>& waypoints, int iteration) override {
    ExecutionResult res;
    const ros::WallTime t0 = ros::WallTime::now();
    const Box3d& fence = ctx_->workspace();
    for (std::size_t i = 0; i < waypoints.size(); ++i)
      if (!fence.contains(waypoints[i].position_m) || !waypoints[i].position_m.allFinite())
        return hold(res, ExecutionStatus::Aborted,
                    "waypoint " + std::to_string(i) + " at " + fmt(waypoints[i].position_m) +
                        " is outside the geofence (the workspace " + fmt(fence.min()) + " to " + fmt(fence.max()) +
                        "); no setpoint of this path was sent");
    {
      std::lock_guard<std::mutex> lock(pose_mutex_);
      flown_m_ = 0.0;
    }
    for (std::size_t i = 0; i < waypoints.size(); ++i) {
      const View& w = waypoints[i];
      const bool last = i + 1 == waypoints.size();
      setTarget(w.position_m, w.yaw_rad);
      std::string why;
      const ExecutionStatus reached = flyTo(w, why);
      if (reached != ExecutionStatus::Success) return hold(res, reached, "waypoint " + std::to_string(i) + ": " + why);
      if (!last && !help_) continue;
      auto cap = captureAfter(ros::Time::now(), w, iteration, last ? CaptureKind::Main : CaptureKind::Help, why);
      if (!cap)
        return hold(res, ctx_->stopRequested() ? ExecutionStatus::Interrupted : ExecutionStatus::Aborted,
                    "waypoint " + std::to_string(i) + ": " + why);
      res.captures.push_back(std::move(*cap));
      res.path_length_m = flown();
      res.flight_time_s = (ros::WallTime::now() - t0).toSec();
    }
    if (!res.captures.empty()) current_ = estimatedView(res.captures.back().view_commanded.tilt_rad);
    res.flight_time_s = (ros::WallTime::now() - t0).toSec();
    res.path_length_m = flown();
    return res;
  }

 private:
  struct StampedPose {
    ros::Time stamp;
    ros::WallTime received;
    Pose T_world_body;
  };

  static std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return b;
  }
  static std::string fmt(const Eigen::Vector3d& p) {
    char b[96];
    std::snprintf(b, sizeof b, "(%.3f, %.3f, %.3f)", p.x(), p.y(), p.z());
    return b;
  }

  void onPose(const geometry_msgs::PoseStamped::ConstPtr& m) {
    StampedPose s{m->header.stamp, ros::WallTime::now(), rb::fromMsg(m->pose)};
    {
      std::lock_guard<std::mutex> lock(pose_mutex_);
      if (!poses_.empty()) flown_m_ += (s.T_world_body.translation() - poses_.back().T_world_body.translation()).norm();
      poses_.push_back(s);
      while (poses_.size() > 2000) poses_.pop_front();
    }
    record(pose_topic_, m);
  }
  // Only the clouds that become captures go into the bag: a depth camera's full stream is
  // gigabytes per mission.
  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(cloud_mutex_);
    cloud_ = m;
  }
  // Queued for the bag's own thread: a write can wait seconds on a busy disk (the kernel throttles
  // writers when dirty pages pile up), and the setpoint stream, which PX4 leaves offboard mode
  // without, must never wait on one (a 1.2 s gap was measured while other tests wrote files).
  template <class M>
  void record(const std::string& topic, const boost::shared_ptr<const M>& m) {
    if (!bag_) return;
    const ros::Time t = m->header.stamp.isZero() ? ros::Time::now() : m->header.stamp;
    {
      std::lock_guard<std::mutex> lock(bag_mutex_);
      if (!bag_open_) return;  // closing, or a write failed
      bag_queue_.push_back([topic, t, m](rosbag::Bag& bag) { bag.write(topic, t, m); });
    }
    bag_cv_.notify_one();
  }
  void writeBag() {
    for (;;) {
      std::deque<std::function<void(rosbag::Bag&)>> batch;
      {
        std::unique_lock<std::mutex> lock(bag_mutex_);
        bag_cv_.wait(lock, [this] { return !bag_queue_.empty() || !bag_open_; });
        if (bag_queue_.empty()) return;
        batch.swap(bag_queue_);
      }
      for (auto& write : batch) {
        try {
          write(*bag_);
        } catch (const rosbag::BagException& e) {
          spdlog::error("ros: the rosbag {}.active stops recording: {}", bag_path_, e.what());
          std::lock_guard<std::mutex> lock(bag_mutex_);
          bag_open_ = false;  // nothing more is queued
          bag_queue_.clear();
          return;
        }
      }
    }
  }

  double flown() const {
    std::lock_guard<std::mutex> lock(pose_mutex_);
    return flown_m_;
  }
  std::optional<StampedPose> lastPose() const {
    std::lock_guard<std::mutex> lock(pose_mutex_);
    if (poses_.empty()) return std::nullopt;
    return poses_.back();
  }
  /// The estimated pose nearest `stamp` (for the config extrinsics).
  std::optional<Pose> poseAt(const ros::Time& stamp) const {
    std::lock_guard<std::mutex> lock(pose_mutex_);
    const StampedPose* best = nullptr;
    for (const auto& p : poses_)
      if (!best || std::abs((p.stamp - stamp).toSec()) < std::abs((best->stamp - stamp).toSec())) best = &p;
    if (!best || std::abs((best->stamp - stamp).toSec()) > pose_timeout_s_) return std::nullopt;
    return best->T_world_body;
  }
  View estimatedView(double tilt_rad) const {
    const auto p = lastPose();
    if (!p) return current_;
    return View(p->T_world_body.translation(), rb::yawOf(p->T_world_body), tilt_rad);
  }

  void setTarget(const Eigen::Vector3d& p, double yaw) {
    std::lock_guard<std::mutex> lock(target_mutex_);
    target_p_ = p;
    target_yaw_ = yaw;
  }
  void holdHere() {
    const auto p = lastPose();
    if (!p) return;
    setTarget(p->T_world_body.translation(), rb::yawOf(p->T_world_body));
    current_ = View(p->T_world_body.translation(), rb::yawOf(p->T_world_body), current_.tilt_rad);
  }
  ExecutionResult& hold(ExecutionResult& res, ExecutionStatus status, const std::string& why) {
    holdHere();
    // Return only once the hold is on the wire (two stream cycles: the one under way may have
    // read the old target).
    const std::uint64_t sent = published_.load();
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(1.0);
    while (published_.load() < sent + 2 && ros::WallTime::now() < end) ros::WallDuration(0.002).sleep();
    res.status = status;
    res.message = why + "; holding at " + fmt(current_.position_m);
    res.path_length_m = flown();
    spdlog::warn("ros: {}", res.message);
    return res;
  }

  // Absolute deadlines keep the mean rate when a wake-up is late.
  void streamSetpoints() {
    const auto period = std::chrono::duration<double>(1.0 / rate_hz_);
    auto next = std::chrono::steady_clock::now();
    while (streaming_) {
      geometry_msgs::PoseStamped sp;
      {
        std::lock_guard<std::mutex> lock(target_mutex_);
        sp = rb::setpoint(target_p_, target_yaw_, frame_id_, ros::Time::now());
      }
      setpoint_pub_.publish(sp);
      record(setpoint_topic_, boost::make_shared<const geometry_msgs::PoseStamped>(sp));
      ++published_;
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      std::this_thread::sleep_until(next);
    }
  }

  /// Waits until the pose stays within the tolerances for settle_s.
  ExecutionStatus flyTo(const View& w, std::string& why) {
    const ros::WallTime start = ros::WallTime::now();
    std::optional<ros::WallTime> inside_since;
    while (true) {
      if (ctx_->stopRequested()) {
        why = "stopped by the user (SIGINT/SIGTERM) while flying";
        return ExecutionStatus::Interrupted;
      }
      const ros::WallTime now = ros::WallTime::now();
      const auto p = lastPose();
      if (!p || (now - p->received).toSec() > pose_timeout_s_) {
        why = "no pose on " + pose_topic_ + (p ? " for " + num((now - p->received).toSec()) + " s" : " at all") +
              " (pose_timeout_s " + num(pose_timeout_s_) + ")";
        return ExecutionStatus::Aborted;
      }
      const double d = (p->T_world_body.translation() - w.position_m).norm();
      const double dyaw = std::abs(wrapAngle(rb::yawOf(p->T_world_body) - w.yaw_rad));
      if (d <= pos_tol_m_ && dyaw <= deg2rad(yaw_tol_deg_)) {
        if (!inside_since) inside_since = now;
        if ((now - *inside_since).toSec() >= settle_s_) return ExecutionStatus::Success;
      } else {
        inside_since.reset();
      }
      if ((now - start).toSec() > waypoint_timeout_s_) {
        why = "not reached within waypoint_timeout_s " + num(waypoint_timeout_s_) + " s (still " + num(d) + " m and " +
              num(rad2deg(dyaw)) + " deg away)";
        return ExecutionStatus::Aborted;
      }
      ros::WallDuration(0.005).sleep();
    }
  }

  /// The first cloud stamped after `arrival`, as a capture with its camera pose at the stamp.
  std::optional<Capture> captureAfter(const ros::Time& arrival, const View& w, int iteration, CaptureKind kind,
                                      std::string& why) {
    const ros::WallTime start = ros::WallTime::now();
    while (true) {
      if (ctx_->stopRequested()) {
        why = "stopped by the user (SIGINT/SIGTERM) while capturing";
        return std::nullopt;
      }
      sensor_msgs::PointCloud2::ConstPtr c;
      {
        std::lock_guard<std::mutex> lock(cloud_mutex_);
        if (cloud_ && cloud_->header.stamp > arrival) c = cloud_;
      }
      const ros::WallTime now = ros::WallTime::now();
      if (const auto p = lastPose(); !p || (now - p->received).toSec() > pose_timeout_s_) {
        why = "no pose on " + pose_topic_ + " while waiting for a cloud";
        return std::nullopt;
      }
      if (c) {
        std::optional<Pose> T_world_camera;
        if (tf_) {
          try {
            const auto t =
                tf_->lookupTransform(frame_id_, c->header.frame_id, c->header.stamp, ros::Duration(pose_timeout_s_));
            Pose T = Pose::Identity();
            const auto& q = t.transform.rotation;
            T.linear() = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
            T.translation() =
                Eigen::Vector3d(t.transform.translation.x, t.transform.translation.y, t.transform.translation.z);
            T_world_camera = T;
          } catch (const tf2::TransformException& e) {
            // The body's tf comes with the pose: a silent pose topic is the cause to report.
            const auto p = lastPose();
            const double age = p ? (ros::WallTime::now() - p->received).toSec() : 1e9;
            why = age > pose_timeout_s_ ? "no pose on " + pose_topic_ + " for " + num(age) +
                                              " s while placing the cloud (pose_timeout_s " + num(pose_timeout_s_) + ")"
                                        : "no transform " + frame_id_ + " -> " + c->header.frame_id +
                                              " at the cloud's stamp: " + e.what();
            return std::nullopt;
          }
        } else if (const auto T_wb = poseAt(c->header.stamp)) {
          T_world_camera = *T_wb * rb::T_body_camera(w.tilt_rad);
        } else {
          why = "no pose near the cloud's stamp";
          return std::nullopt;
        }
        record(cloud_topic_, c);
        Capture cap;
        cap.kind = kind;
        cap.iteration = iteration;
        cap.view_commanded = w;
        cap.stamp_s = c->header.stamp.toSec();
        cap.T_world_camera_estimated = *T_world_camera;
        try {
          cap.points_camera = rb::fromCloud(*c);
        } catch (const Error& e) {
          why = e.what();
          return std::nullopt;
        }
        return cap;
      }
      if ((now - start).toSec() > cloud_timeout_s_) {
        why = "no cloud on " + cloud_topic_ + " within cloud_timeout_s " + num(cloud_timeout_s_) + " s of arriving";
        return std::nullopt;
      }
      ros::WallDuration(0.005).sleep();
    }
  }

  const PlanningContext* ctx_ = nullptr;
  std::string master_uri_;
  std::string setpoint_topic_ = "/mavros/setpoint_position/local";
  std::string pose_topic_ = "/mavros/local_position/pose";
  std::string cloud_topic_ = "/camera/depth/points";
  std::string frame_id_ = "map";
  double rate_hz_ = 30.0;
  double pos_tol_m_ = 0.05, yaw_tol_deg_ = 3.0, settle_s_ = 0.3;
  double waypoint_timeout_s_ = 60.0, pose_timeout_s_ = 0.5, cloud_timeout_s_ = 5.0, connect_timeout_s_ = 10.0;
  std::string extrinsics_ = "tf";
  bool help_ = true;
  std::string positioning_ = "mocap";
  double custom_position_sigma_m_ = 0.001, custom_yaw_sigma_deg_ = 0.1;
  std::string bag_path_;
  PoseErrorModel pose_error_;

  std::unique_ptr<ros::NodeHandle> nh_;
  ros::CallbackQueue queue_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
  ros::Publisher setpoint_pub_;
  ros::Subscriber pose_sub_, cloud_sub_;
  std::unique_ptr<tf2_ros::Buffer> tf_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unique_ptr<rosbag::Bag> bag_;
  std::mutex bag_mutex_;  // guards the queue and bag_open_; only bag_thread_ writes the bag
  std::condition_variable bag_cv_;
  std::deque<std::function<void(rosbag::Bag&)>> bag_queue_;
  bool bag_open_ = false;
  std::thread bag_thread_;

  mutable std::mutex pose_mutex_, cloud_mutex_, target_mutex_;
  std::deque<StampedPose> poses_;
  double flown_m_ = 0.0;  // estimated path length since the step began (guarded by pose_mutex_)
  sensor_msgs::PointCloud2::ConstPtr cloud_;
  Eigen::Vector3d target_p_ = Eigen::Vector3d::Zero();
  double target_yaw_ = 0.0;
  std::atomic<bool> streaming_{false};
  std::atomic<std::uint64_t> published_{0};
  std::thread stream_thread_;
  View current_;
};

}  // namespace vantage::executor

VANTAGE_EXPORT_EXECUTOR(ros, vantage::executor::RosUav,
                        "a UAV flown through ROS (PX4/MAVROS setpoints, pose topic, PointCloud2 depth camera, tf2)")
