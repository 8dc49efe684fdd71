#pragma once
// Simulated RGB-D depth camera: ray-cast against the scene, axial noise growing with distance.
#include <Eigen/Core>
#include <random>
#include <vector>

#include "vantage/camera_model.hpp"
#include "vantage/geometry.hpp"

namespace vantage::sim {

class Scene;

struct DepthNoise {
  // sigma(z) = a + b (z - c)^2 metres, as measured for structured-light sensors.
  double a_m = 0.0012;
  double b_per_m = 0.0019;
  double c_m = 0.4;
  bool enabled = true;
  double sigma(double z_m) const { return enabled ? a_m + b_per_m * (z_m - c_m) * (z_m - c_m) : 0.0; }
};

class DepthCamera {
 public:
  /// Rays are cast on `threads` workers; the images are the same at any count.
  DepthCamera(const Scene& scene, const CameraModel& camera, const DepthNoise& noise, int pixel_step = 1,
              int threads = 1);
  /// Points in the camera optical frame seen from the true pose; pixels whose true depth is
  /// outside [near, far] return nothing.
  std::vector<Eigen::Vector3f> capture(const Pose& T_world_camera_true, std::mt19937_64& rng) const;
  /// Depth image (row-major, width x height of the subsampled image), 0 where no return.
  std::vector<float> depthImage(const Pose& T_world_camera_true, std::mt19937_64* rng) const;

 private:
  const Scene& scene_;
  CameraModel camera_;
  DepthNoise noise_;
  int step_;
  int threads_;
};

}  // namespace vantage::sim
