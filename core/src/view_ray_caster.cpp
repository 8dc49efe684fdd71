#include "vantage/view_ray_caster.hpp"

#include "vantage/world_model.hpp"

namespace vantage {

void ViewRayCaster::configure(const CameraModel& camera, int ray_step_px, double occupied_threshold,
                              const Box3d& target_box) {
  CameraModel c = camera;
  if (ray_step_px > 0) c.ray_step_px = ray_step_px;
  rays_ = c.subsampledRays();
  near_m_ = c.near_m;
  far_m_ = c.far_m;
  occupied_ = static_cast<float>(occupied_threshold);
  target_ = target_box;
  have_grid_ = false;
}

const OccupancyGrid& ViewRayCaster::snapshot(const WorldModel& map, const std::vector<View>& views) {
  Box3d need = target_;
  for (const auto& v : views) need.extend(v.position_m);
  const bool fresh = have_grid_ && grid_.revision() == map.revision() && grid_.bounds().contains(need);
  if (!fresh) {
    // A margin so that small moves (hill climbing) reuse the snapshot.
    Box3d region = need;
    region.extend(need.min() - Eigen::Vector3d::Constant(0.5));
    region.extend(need.max() + Eigen::Vector3d::Constant(0.5));
    grid_ = OccupancyGrid(map, region);
    have_grid_ = true;
  }
  return grid_;
}

}  // namespace vantage
