#pragma once
// Shared geometric types. Frames: `world` is z-up (metres); the UAV body is x-forward, y-left,
// z-up and can only yaw; the camera optical frame is z-forward, x-right, y-down (ROS/OpenCV).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vantage {

/// A rigid 6-DoF transform, e.g. T_world_camera maps camera-frame points into the world frame.
using Pose = Eigen::Isometry3d;
using Box3d = Eigen::AlignedBox3d;

/// A viewpoint of the UAV-mounted camera: the UAV yaws, the camera is pitched down by a fixed tilt.
struct View {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< camera optical centre, world frame
  double yaw_rad = 0.0;                                  ///< heading about world z; 0 looks along +x
  double tilt_rad = 0.0;                                 ///< camera pitch below the horizon (positive looks down)

  View() = default;
  View(const Eigen::Vector3d& p, double yaw, double tilt) : position_m(p), yaw_rad(yaw), tilt_rad(tilt) {}

  /// Camera optical frame -> world.
  Pose T_world_camera() const;
  /// Unit optical axis in the world frame.
  Eigen::Vector3d forward() const;
};

/// Wraps an angle to (-pi, pi].
double wrapAngle(double a_rad);
constexpr double kPi = 3.14159265358979323846;
constexpr double deg2rad(double d) { return d * kPi / 180.0; }
constexpr double rad2deg(double r) { return r * 180.0 / kPi; }

}  // namespace vantage
