#pragma once
// What the ROS executor and `vantage ros-sim` share: the frames, the conversions between
// Vantage's views and ROS messages, and the ROS start-up. Internal to plugins/executor/ros.
//
// Frames (REP 103/105, MAVROS' local ENU): `map` is the world (x east, y north, z up); the
// body frame `base_link` is at the camera's optical centre, x forward, z up, turned by the yaw
// only (a multirotor hovers level); the camera optical frame (x right, y down, z forward) is
// the body frame pitched down by the mount's tilt. A View is the body pose plus that tilt.
#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "vantage/errors.hpp"
#include "vantage/geometry.hpp"

namespace vantage::ros_bridge {

inline const char* const kBodyFrame = "base_link";
inline const char* const kCameraFrame = "camera_depth_optical_frame";

/// The camera optical frame in the body frame for a mount tilted down by `tilt_rad`.
inline Pose T_body_camera(double tilt_rad) { return View(Eigen::Vector3d::Zero(), 0.0, tilt_rad).T_world_camera(); }

inline Pose T_world_body(const Eigen::Vector3d& p, double yaw_rad) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = p;
  return T;
}

inline geometry_msgs::Pose toMsg(const Pose& T) {
  geometry_msgs::Pose m;
  const Eigen::Quaterniond q(T.linear());
  m.position.x = T.translation().x();
  m.position.y = T.translation().y();
  m.position.z = T.translation().z();
  m.orientation.w = q.w();
  m.orientation.x = q.x();
  m.orientation.y = q.y();
  m.orientation.z = q.z();
  return m;
}

inline Pose fromMsg(const geometry_msgs::Pose& m) {
  Pose T = Pose::Identity();
  Eigen::Quaterniond q(m.orientation.w, m.orientation.x, m.orientation.y, m.orientation.z);
  if (q.norm() < 1e-9) q = Eigen::Quaterniond::Identity();  // an unset orientation
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(m.position.x, m.position.y, m.position.z);
  return T;
}

/// Heading of a body orientation: the angle of its x axis about world z.
inline double yawOf(const Pose& T) {
  const Eigen::Vector3d x = T.linear().col(0);
  return std::atan2(x.y(), x.x());
}

inline geometry_msgs::PoseStamped setpoint(const Eigen::Vector3d& p, double yaw_rad, const std::string& frame,
                                           const ros::Time& stamp) {
  geometry_msgs::PoseStamped m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.pose = toMsg(T_world_body(p, yaw_rad));
  return m;
}

/// An XYZ float cloud (the layout openni2's `depth/points` uses, unorganised).
inline sensor_msgs::PointCloud2 toCloud(const std::vector<Eigen::Vector3f>& points, const std::string& frame,
                                        const ros::Time& stamp) {
  sensor_msgs::PointCloud2 c;
  c.header.frame_id = frame;
  c.header.stamp = stamp;
  sensor_msgs::PointCloud2Modifier mod(c);
  mod.setPointCloud2FieldsByString(1, "xyz");
  mod.resize(points.size());
  sensor_msgs::PointCloud2Iterator<float> x(c, "x"), y(c, "y"), z(c, "z");
  for (const auto& p : points) {
    *x = p.x(), *y = p.y(), *z = p.z();
    ++x, ++y, ++z;
  }
  return c;
}

/// The finite points of a cloud with float x, y, z fields (organised or not); throws when the
/// cloud has no such fields.
inline std::vector<Eigen::Vector3f> fromCloud(const sensor_msgs::PointCloud2& c) {
  bool has_xyz[3] = {false, false, false};
  for (const auto& f : c.fields) {
    if (f.datatype != sensor_msgs::PointField::FLOAT32) continue;
    if (f.name == "x") has_xyz[0] = true;
    if (f.name == "y") has_xyz[1] = true;
    if (f.name == "z") has_xyz[2] = true;
  }
  if (!has_xyz[0] || !has_xyz[1] || !has_xyz[2])
    throw IoError("PointCloud2 in frame '" + c.header.frame_id + "' has no float32 x, y, z fields");
  std::vector<Eigen::Vector3f> out;
  out.reserve(std::size_t(c.width) * c.height);
  sensor_msgs::PointCloud2ConstIterator<float> x(c, "x"), y(c, "y"), z(c, "z");
  for (; x != x.end(); ++x, ++y, ++z)
    if (std::isfinite(*x) && std::isfinite(*y) && std::isfinite(*z)) out.emplace_back(*x, *y, *z);
  return out;
}

/// ros::init once per process, without roscpp's SIGINT handler (Vantage's own stops the mission
/// at a safe point, holding the UAV), against `master_uri` (empty: ROS_MASTER_URI).
inline void initOnce(const std::string& node_name, const std::string& master_uri) {
  if (ros::isInitialized()) return;
  std::map<std::string, std::string> remap;
  if (!master_uri.empty()) remap["__master"] = master_uri;
  ros::init(remap, node_name, ros::init_options::NoSigintHandler | ros::init_options::AnonymousName);
}

/// Throws when no master answers within `timeout_s`.
inline void waitForMaster(double timeout_s) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (!ros::master::check()) {
    if (ros::WallTime::now() > end)
      throw IoError("no ROS master answers at " + ros::master::getURI() + " (waited " +
                    std::to_string(int(std::lround(timeout_s * 1000))) +
                    " ms); start roscore, or set ROS_MASTER_URI or the executor's master_uri");
    ros::WallDuration(0.1).sleep();
  }
}

}  // namespace vantage::ros_bridge
