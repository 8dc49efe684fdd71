#pragma once
// The second peer of `vantage bench eval` and `vantage bench scale`: the map as an OpenVDB grid,
// each ray marched cell by cell with OpenVDB's DDA — what a user would pick for fast voxel ray
// casting. OpenVDB stays behind this header (its headers cost ~30 s of compile time a file).
#include <memory>
#include <vector>

#include "vantage/camera_model.hpp"
#include "vantage/geometry.hpp"
#include "vantage/information.hpp"
#include "vantage/world_model.hpp"

namespace vantage::experiments {

class VdbPeer {
 public:
  /// Copies `map` into a FloatGrid of occupancy probability: background 0.5 (unknown), every
  /// octree leaf a voxel, every pruned node a tile of the same extent.
  explicit VdbPeer(const WorldModel& map);
  ~VdbPeer();

  /// Scores `views` as ViewRayCaster does (the same rays, the slab test against the cell-snapped
  /// `target_box`, a cell counted once the ray is inside it in [near, far], a ray stopped by the
  /// first cell with P > occupied, also before the box), but every ray walks every cell from the
  /// camera with math::DDA and a ValueAccessor: no empty-space skipping, no pixel culling.
  void scoreBatch(const std::vector<View>& views, const CameraModel& camera, double occupied, const Box3d& target_box,
                  const GaussianKernel& kernel, std::vector<double>& scores, int threads) const;

  double memoryMiB() const;  ///< the grid's own estimate (Grid::memUsage)
  double buildSeconds() const { return build_s_; }
  std::size_t activeVoxels() const;  ///< known cells, tiles counted by their voxels

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double build_s_ = 0;
};

}  // namespace vantage::experiments
