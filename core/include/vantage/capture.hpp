#pragma once
// A point cloud captured by the UAV's camera, with the pose the UAV believed it had. The true
// pose, where a simulator knows it, travels apart (ExecutionResult::true_poses): only the
// evaluation reads it.
#include <Eigen/Core>
#include <vector>

#include "vantage/geometry.hpp"

namespace vantage {

enum class CaptureKind { Main, Help };
const char* toString(CaptureKind kind);  ///< "main", "help"

struct Capture {
  CaptureKind kind = CaptureKind::Main;
  int iteration = 0;                                 ///< NBV step that captured it
  double stamp_s = 0.0;                              ///< capture time (mission clock or the sensor's stamp)
  std::vector<Eigen::Vector3f> points_camera;        ///< optical frame (m)
  Pose T_world_camera_estimated = Pose::Identity();  ///< what the UAV's state estimate says
  View view_commanded;                               ///< the view the UAV was sent to
};

/// Points of a capture in the world frame under `T_world_camera`.
std::vector<Eigen::Vector3f> toWorld(const std::vector<Eigen::Vector3f>& points_camera, const Pose& T_world_camera);

}  // namespace vantage
