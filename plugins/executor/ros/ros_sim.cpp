// vantage ros-sim: the far side of the `ros` executor for tests and dry runs at home. Plays a
// MAVROS UAV and an openni2 depth camera from Vantage's own simulator: follows the position
// setpoints with the config's speed limits, publishes the estimated pose and its tf, and depth
// clouds rendered from the true pose (the estimate plus an error drawn from the positioning
// model at every new setpoint, as `sim_uav` does). Fault injection for the executor's tests:
// --silence-pose-after, --freeze-after.
#include <geometry_msgs/TransformStamped.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "ros_bridge.hpp"
#include "vantage/config.hpp"
#include "vantage/mission.hpp"
#include "vantage/registry.hpp"
#include "vantage/sim/depth_camera.hpp"
#include "vantage/sim/scene.hpp"

using namespace vantage;
namespace rb = vantage::ros_bridge;

namespace {

std::atomic<bool> g_stop{false};
extern "C" void onSignal(int) { g_stop.store(true); }

geometry_msgs::TransformStamped toTf(const Pose& T, const std::string& parent, const std::string& child,
                                     const ros::Time& stamp) {
  geometry_msgs::TransformStamped t;
  t.header.frame_id = parent;
  t.header.stamp = stamp;
  t.child_frame_id = child;
  const geometry_msgs::Pose p = rb::toMsg(T);
  t.transform.translation.x = p.position.x;
  t.transform.translation.y = p.position.y;
  t.transform.translation.z = p.position.z;
  t.transform.rotation = p.orientation;
  return t;
}

struct State {
  Eigen::Vector3d est_p = Eigen::Vector3d::Zero();  // what the pose topic says
  double est_yaw = 0.0;
  Eigen::Vector3d bias_p = Eigen::Vector3d::Zero();  // true = estimate + bias
  double bias_yaw = 0.0;
  ros::Time stamp;  // of the last published pose
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "vantage ros-sim: a simulated MAVROS UAV with a depth camera, on ROS topics, for the `ros` "
      "executor (docs/real-uav.md).\nExample:\n  roscore &  vantage ros-sim configs/ros_sim.yaml &  "
      "vantage run configs/ros_sim.yaml",
      "vantage ros-sim"};
  std::string config_path, master_uri, positioning = "mocap", setpoint_log, cloud_log;
  std::string setpoint_topic = "/mavros/setpoint_position/local", pose_topic = "/mavros/local_position/pose",
              cloud_topic = "/camera/depth/points", frame = "map";
  double pose_rate_hz = 50, cloud_rate_hz = 5, silence_after_s = -1, freeze_after_s = -1;
  std::optional<double> tilt_deg;
  int pixel_step = 1;
  std::vector<std::string> plugin_dirs;
  app.add_option("config", config_path, "the mission config: scene, camera, UAV limits and start")->required();
  app.add_option("--master-uri", master_uri, "ROS master (default: ROS_MASTER_URI)");
  app.add_option("--positioning", positioning, "pose estimate error: gps, mocap, none")
      ->check(CLI::IsMember({"gps", "mocap", "none"}))
      ->capture_default_str();
  app.add_option("--tilt-deg", tilt_deg, "camera mount tilt below the horizon (default: the initializer's tau_deg)");
  app.add_option("--pose-rate-hz", pose_rate_hz, "pose and tf rate")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  app.add_option("--cloud-rate-hz", cloud_rate_hz, "depth cloud rate")
      ->check(CLI::Range(0.1, 60.0))
      ->capture_default_str();
  app.add_option("--pixel-step", pixel_step, "render every N-th pixel")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--setpoint-topic", setpoint_topic)->capture_default_str();
  app.add_option("--pose-topic", pose_topic)->capture_default_str();
  app.add_option("--cloud-topic", cloud_topic)->capture_default_str();
  app.add_option("--frame-id", frame)->capture_default_str();
  app.add_option("--setpoint-log", setpoint_log, "write every setpoint received: wall_s,x,y,z,yaw_rad");
  app.add_option("--cloud-log", cloud_log, "write every cloud published: stamp_s,est x,y,z,yaw,true x,y,z,yaw");
  app.add_option("--silence-pose-after", silence_after_s,
                 "stop publishing the pose this long after the first setpoint");
  app.add_option("--freeze-after", freeze_after_s, "stop moving this long after the first setpoint");
  app.add_option("--plugin-path", plugin_dirs, "extra plugin folder (to read the config)");
  CLI11_PARSE(app, argc, argv);

  try {
    std::vector<std::string> dirs = plugin_dirs;
    for (const auto& d : PluginRegistry::defaultSearchPath()) dirs.push_back(d);
    PluginRegistry registry(dirs);
    const MissionConfig cfg = loadConfig(config_path, registry);
    const WorldGeometry world = worldGeometry(cfg);
    if (!world.scene) throw ConfigError(config_path + ": scene.name is none; ros-sim renders a simulated scene");
    if (!tilt_deg) {
      const auto& init = cfg.role(Role::Initializer).params;
      tilt_deg = init.has("tau_deg") ? init.getDouble("tau_deg") : 30.5;
    }
    const Pose T_body_cam = rb::T_body_camera(deg2rad(*tilt_deg));
    const PoseErrorModel err = positioningPreset(positioning);
    const sim::DepthCamera camera(*world.scene, cfg.camera.model(), sim::DepthNoise{}, pixel_step);
    std::mt19937_64 rng(cfg.seed ^ 0x526f7353696dULL);         // "RosSim": not the executor's streams
    std::mt19937_64 camera_rng(cfg.seed ^ 0x43616d657261ULL);  // the cloud thread's own
    std::normal_distribution<double> g(0.0, 1.0);

    if (master_uri.empty() && !std::getenv("ROS_MASTER_URI"))
      throw ConfigError("no ROS master named: set ROS_MASTER_URI or --master-uri");
    rb::initOnce("vantage_ros_sim", master_uri);
    rb::waitForMaster(10.0);
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    ros::NodeHandle nh;
    ros::Publisher pose_pub = nh.advertise<geometry_msgs::PoseStamped>(pose_topic, 50);
    ros::Publisher cloud_pub = nh.advertise<sensor_msgs::PointCloud2>(cloud_topic, 2);
    tf2_ros::TransformBroadcaster tf_pub;
    tf2_ros::StaticTransformBroadcaster static_tf;
    static_tf.sendTransform(toTf(T_body_cam, rb::kBodyFrame, rb::kCameraFrame, ros::Time::now()));

    std::mutex m;
    State s;
    s.est_p = world.uav.start.position_m;
    s.est_yaw = world.uav.start.yaw_rad;
    std::optional<Eigen::Vector3d> target_p;
    double target_yaw = 0.0;
    std::optional<ros::WallTime> first_setpoint;
    std::ofstream splog;
    std::string splog_pending;  // lines received, not yet written (guarded by m)
    if (!setpoint_log.empty()) splog.open(setpoint_log);
    auto onSetpoint = [&](const geometry_msgs::PoseStamped::ConstPtr& msg) {
      const Pose T = rb::fromMsg(msg->pose);
      const Eigen::Vector3d p = T.translation();
      const double yaw = rb::yawOf(T);
      std::lock_guard<std::mutex> lock(m);
      // Kept in memory here and written by the main loop: a write to a busy disk can block for
      // seconds, and the stamps would then be of when the spinner got to the setpoint.
      if (splog.is_open()) {
        char line[160];
        std::snprintf(line, sizeof line, "%.9f,%.9f,%.9f,%.9f,%.9f\n", ros::WallTime::now().toSec(), p.x(), p.y(),
                      p.z(), yaw);
        splog_pending += line;
      }
      if (!first_setpoint) first_setpoint = ros::WallTime::now();
      // A new goal: the UAV will arrive with a fresh positioning error.
      if (!target_p || (p - *target_p).norm() > 1e-4 || std::abs(wrapAngle(yaw - target_yaw)) > 1e-4) {
        s.bias_p = err.position_sigma_m * drawVector(g, rng);
        s.bias_yaw = err.yaw_sigma_rad * g(rng);
      }
      target_p = p;
      target_yaw = yaw;
    };
    ros::Subscriber sp_sub = nh.subscribe<geometry_msgs::PoseStamped>(
        setpoint_topic, 50, onSetpoint, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
    ros::AsyncSpinner spinner(1);
    spinner.start();

    const auto writeSetpoints = [&] {
      std::string lines;
      {
        std::lock_guard<std::mutex> lock(m);
        lines.swap(splog_pending);
      }
      if (!lines.empty()) splog << lines << std::flush;
    };
    auto since_first = [&]() -> double {
      return first_setpoint ? (ros::WallTime::now() - *first_setpoint).toSec() : -1.0;
    };
    std::thread cloud_thread([&] {
      std::ofstream clog;
      if (!cloud_log.empty()) clog.open(cloud_log);
      clog << std::fixed << std::setprecision(9);
      ros::WallRate rate(cloud_rate_hz);
      while (!g_stop && ros::ok()) {
        State now;
        {
          std::lock_guard<std::mutex> lock(m);
          now = s;
        }
        if (!now.stamp.isZero()) {
          const Pose T_true = rb::T_world_body(now.est_p + now.bias_p, now.est_yaw + now.bias_yaw) * T_body_cam;
          const auto pts = camera.capture(T_true, camera_rng);
          cloud_pub.publish(rb::toCloud(pts, rb::kCameraFrame, now.stamp));
          if (clog.is_open())
            clog << now.stamp.toSec() << ',' << now.est_p.x() << ',' << now.est_p.y() << ',' << now.est_p.z() << ','
                 << now.est_yaw << ',' << (now.est_p + now.bias_p).x() << ',' << (now.est_p + now.bias_p).y() << ','
                 << (now.est_p + now.bias_p).z() << ',' << now.est_yaw + now.bias_yaw << std::endl;
        }
        rate.sleep();
      }
    });

    std::printf("ros-sim: %s at %s; UAV at (%.2f, %.2f, %.2f); pose on %s, clouds on %s, setpoints from %s\n",
                world.scene->name.c_str(), ros::master::getURI().c_str(), s.est_p.x(), s.est_p.y(), s.est_p.z(),
                pose_topic.c_str(), cloud_topic.c_str(), setpoint_topic.c_str());
    std::fflush(stdout);
    const double dt = 1.0 / pose_rate_hz;
    const double v = world.uav.max_speed_mps, w = world.uav.max_yaw_rate_radps;
    ros::WallRate rate(pose_rate_hz);
    while (!g_stop && ros::ok()) {
      geometry_msgs::PoseStamped pose;
      bool publish = true;
      {
        std::lock_guard<std::mutex> lock(m);
        const double t = since_first();
        const bool frozen = freeze_after_s >= 0 && t >= freeze_after_s;
        if (target_p && !frozen) {
          const Eigen::Vector3d d = *target_p - s.est_p;
          const double step = v * dt;
          s.est_p = d.norm() <= step ? *target_p : Eigen::Vector3d(s.est_p + d.normalized() * step);
          const double dyaw = wrapAngle(target_yaw - s.est_yaw);
          s.est_yaw = std::abs(dyaw) <= w * dt ? target_yaw : wrapAngle(s.est_yaw + (dyaw > 0 ? 1 : -1) * w * dt);
        }
        publish = !(silence_after_s >= 0 && t >= silence_after_s);
        s.stamp = ros::Time::now();
        pose.header.frame_id = frame;
        pose.header.stamp = s.stamp;
        pose.pose = rb::toMsg(rb::T_world_body(s.est_p, s.est_yaw));
      }
      if (publish) {
        pose_pub.publish(pose);
        tf_pub.sendTransform(toTf(rb::fromMsg(pose.pose), frame, rb::kBodyFrame, pose.header.stamp));
      }
      writeSetpoints();
      rate.sleep();
    }
    writeSetpoints();
    cloud_thread.join();
    spinner.stop();
    ros::shutdown();
    return 0;
  } catch (const Error& e) {
    std::fprintf(stderr, "vantage ros-sim: error: %s\n", e.what());
    return 2;
  }
}
