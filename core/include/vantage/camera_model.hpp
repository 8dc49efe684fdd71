#pragma once
// Pinhole depth camera (docs/method.md, "Sensor model").
#include <Eigen/Core>
#include <vector>

namespace vantage {

struct FrustumBounds {
  double x_min, x_max, y_min, y_max;  ///< camera-frame extent at the queried depth (m)
};

struct CameraModel {
  double fx = 0, fy = 0;  ///< focal lengths (px)
  double cx = 0, cy = 0;  ///< principal point (px)
  int width = 0, height = 0;
  double near_m = 0.35;  ///< no return closer than this depth
  double far_m = 3.0;    ///< no return beyond this depth
  int ray_step_px = 10;  ///< the scorer casts one ray per ray_step_px x ray_step_px pixel block

  /// Primesense / Asus Xtion: 54 x 45 deg field of view, 640 x 480, 0.35-3 m.
  static CameraModel primesense();
  /// Pinhole from fields of view (deg) with the principal point at the image centre.
  static CameraModel fromFov(double hfov_deg, double vfov_deg, int width, int height, double near_m, double far_m);

  double hfovRad() const;
  double vfovRad() const;

  /// Frustum cross-section at depth d (standard form, docs/method.md):
  /// x in [-cx d/fx, (w-cx) d/fx], y in [-cy d/fy, (h-cy) d/fy].
  FrustumBounds frustumAt(double depth_m) const;
  /// True when a camera-frame point lies inside the frustum and within [near, far].
  bool inFrustum(const Eigen::Vector3d& p_camera) const;

  /// Camera-frame ray through pixel (u, v) (pixel-corner coordinates), scaled to unit depth (z = 1).
  Eigen::Vector3d pixelRay(double u, double v) const { return Eigen::Vector3d((u - cx) / fx, (v - cy) / fy, 1.0); }
  /// Rays through the centres of the ray_step_px blocks, z = 1, row-major.
  std::vector<Eigen::Vector3d> subsampledRays() const;
  int raysPerRow() const { return width / ray_step_px; }
  int raysPerColumn() const { return height / ray_step_px; }

  /// Empty when valid, else what is wrong ("fx = -1. Violated constraint: fx > 0").
  std::string validate() const;
};

}  // namespace vantage
