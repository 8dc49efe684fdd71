#include "vantage/geometry.hpp"

#include <cmath>

#include "vantage/capture.hpp"
#include "vantage/errors.hpp"
#include "vantage/target_volume.hpp"

namespace vantage {

Pose View::T_world_camera() const {
  // Columns: camera x (right), y (down), z (forward) expressed in the world frame.
  const double cy = std::cos(yaw_rad), sy = std::sin(yaw_rad);
  const double ct = std::cos(tilt_rad), st = std::sin(tilt_rad);
  const Eigen::Vector3d forward_body(ct, 0.0, -st), right_body(0.0, -1.0, 0.0), down_body(-st, 0.0, -ct);
  Eigen::Matrix3d R_world_body;
  R_world_body << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
  Eigen::Matrix3d R;
  R.col(0) = R_world_body * right_body;
  R.col(1) = R_world_body * down_body;
  R.col(2) = R_world_body * forward_body;
  Pose T = Pose::Identity();
  T.linear() = R;
  T.translation() = position_m;
  return T;
}

Eigen::Vector3d View::forward() const {
  return Eigen::Vector3d(std::cos(yaw_rad) * std::cos(tilt_rad), std::sin(yaw_rad) * std::cos(tilt_rad),
                         -std::sin(tilt_rad));
}

double wrapAngle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0) a += 2.0 * kPi;
  return a - kPi;
}

std::vector<Eigen::Vector3f> toWorld(const std::vector<Eigen::Vector3f>& pts, const Pose& T) {
  const Eigen::Matrix3f R = T.linear().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  std::vector<Eigen::Vector3f> out;
  out.reserve(pts.size());
  for (const auto& p : pts) out.push_back(R * p + t);
  return out;
}

TargetVolume::TargetVolume(const TargetObject& object, double scale, Shape shape) : object_(object) {
  Eigen::Vector3d half;
  if (shape == Shape::Cube) {
    half.setConstant(0.5 * scale * std::max(2.0 * object.radius_m, object.height_m));
  } else {
    half = 0.5 * scale * Eigen::Vector3d(2.0 * object.radius_m, 2.0 * object.radius_m, object.height_m);
  }
  box_ = Box3d(object.center_m - half, object.center_m + half);
}

TargetVolume::Shape TargetVolume::parseShape(const std::string& s) {
  if (s == "cube") return Shape::Cube;
  if (s == "per_axis") return Shape::PerAxis;
  throw ConfigError("target shape '" + s + "' is not one of {cube, per_axis}");
}

}  // namespace vantage
