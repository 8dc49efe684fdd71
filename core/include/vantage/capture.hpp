#pragma once
// A point cloud captured by the UAV's camera, with both the pose the UAV believed and the truth.
#include <vector>

#include <Eigen/Core>

#include "vantage/geometry.hpp"

namespace vantage {

enum class CaptureKind { Main, Help };

struct Capture {
  CaptureKind kind = CaptureKind::Main;
  int iteration = 0;                          ///< NBV step that captured it
  std::vector<Eigen::Vector3f> points_camera;  ///< optical frame (m)
  Pose T_world_camera_estimated = Pose::Identity();  ///< what the UAV's state estimate says
  Pose T_world_camera_true = Pose::Identity();       ///< ground truth (simulation only)
  View view_commanded;                              ///< the view the UAV was sent to
};

/// Points of `capture` in the world frame under `T_world_camera`.
std::vector<Eigen::Vector3f> toWorld(const std::vector<Eigen::Vector3f>& points_camera, const Pose& T_world_camera);

}  // namespace vantage
