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
  virtual ~VdbPeer() = default;

  /// Scores `views` as ViewRayCaster does (the same rays, the slab test against the cell-snapped
  /// `target_box`, a cell counted once the ray is inside it in [near, far], a ray stopped by the
  /// first cell with P > occupied, also before the box), but every ray walks every cell from the
  /// camera with math::DDA and a ValueAccessor: no empty-space skipping, no pixel culling.
  virtual void scoreBatch(const std::vector<View>& views, const CameraModel& camera, double occupied,
                          const Box3d& target_box, const GaussianKernel& kernel, std::vector<double>& scores,
                          int threads) const = 0;

  virtual double memoryMiB() const = 0;  ///< the grid's own estimate (Grid::memUsage)
  virtual double buildSeconds() const = 0;
  virtual std::size_t activeVoxels() const = 0;  ///< known cells, tiles counted by their voxels
};

/// Copies `map` into a FloatGrid of occupancy probability: background 0.5 (unknown), every
/// octree leaf a voxel, every pruned node a tile of the same extent. The peer is a module of its
/// own (vantage/vantage_vdb_peer.so beside this library), loaded on the first call: OpenVDB takes
/// about 0.1 s to load, which every `vantage run` of a sweep paid while only the benchmarks use it.
std::unique_ptr<VdbPeer> makeVdbPeer(const WorldModel& map);

}  // namespace vantage::experiments
