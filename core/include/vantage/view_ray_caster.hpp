#pragma once
// Shared machinery of ray-casting scorers: per batch a dense snapshot of the map (cached by map
// revision), per view the camera's subsampled rays, per ray Amanatides-Woo traversal. A ray is
// stopped by the first cell with P > occupied_threshold, also outside the target volume; only the
// cells inside the target volume and at depths in [near, far] are passed to the scorer's kernel. Kernels are templates: no
// virtual call or allocation per ray or voxel.
#include <mutex>
#include <vector>

#include "vantage/camera_model.hpp"
#include "vantage/geometry.hpp"
#include "vantage/occupancy_grid.hpp"
#include "vantage/parallel.hpp"
#include "vantage/target_volume.hpp"

namespace vantage {

class WorldModel;

class ViewRayCaster {
 public:
  /// `ray_step_px` <= 0 uses the camera's own subsampling.
  void configure(const CameraModel& camera, int ray_step_px, double occupied_threshold, const Box3d& target_box);

  /// The snapshot for scoring `views` on `map`: rebuilt when the map changed or the views reach
  /// outside it. Covers the target box and every view, so every cell a ray can cross before
  /// leaving the target volume is inside it.
  const OccupancyGrid& snapshot(const WorldModel& map, const std::vector<View>& views);

  /// Sum over rays of kernel(cell_index, p) for the cells inside the target volume a ray
  /// reaches before it is stopped; kernel(...) returns the cell's contribution.
  template <class Kernel>
  double scoreView(const OccupancyGrid& grid, const View& view, Kernel&& kernel) const;

  /// Scores every view on all `threads`; identical results for any thread count.
  template <class Kernel>
  void scoreBatch(const WorldModel& map, const std::vector<View>& views, std::vector<double>& scores, int threads,
                  Kernel&& kernel) {
    const OccupancyGrid& grid = snapshot(map, views);
    parallelFor(views.size(), threads, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) scores[i] = scoreView(grid, views[i], kernel);
    });
  }

  const std::vector<Eigen::Vector3d>& rays() const { return rays_; }
  const Box3d& targetBox() const { return target_; }

 private:
  std::vector<Eigen::Vector3d> rays_;  // camera frame, z = 1
  double near_m_ = 0.35, far_m_ = 3.0;
  float occupied_ = 0.8f;
  Box3d target_;
  OccupancyGrid grid_;
  bool have_grid_ = false;
};

template <class Kernel>
double ViewRayCaster::scoreView(const OccupancyGrid& grid, const View& view, Kernel&& kernel) const {
  const Pose T = view.T_world_camera();
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d o = T.translation();
  const float occ = occupied_;
  double total = 0.0;
  for (const Eigen::Vector3d& ray_cam : rays_) {
    // The ray's z is 1 in the camera frame, so its parameter is the depth and far_m bounds it.
    const Eigen::Vector3d dir = R * ray_cam;
    double t0, t1;
    // Only depths in [near, far] are observable (the frustum of METHOD.md); cells nearer than
    // near_m can still occlude.
    if (!clipRayToBox(target_, o, dir, near_m_, far_m_, t0, t1)) continue;
    bool blocked = false;
    if (t0 > 0.0)
      grid.traverse(o, dir, 0.0, t0, [&](std::size_t, float p, double t) {
        if (t >= t0) return false;  // reached the target box
        if (p > occ) {
          blocked = true;
          return false;
        }
        return true;
      });
    if (blocked) continue;
    grid.traverse(o, dir, t0, t1, [&](std::size_t idx, float p, double) {
      total += kernel(idx, p);
      return p <= occ;  // the occupied cell is observed, then the ray ends
    });
  }
  return total;
}

}  // namespace vantage
