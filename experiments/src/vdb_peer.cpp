#include "vdb_peer.hpp"

#include <octomap/OcTree.h>
#include <openvdb/math/DDA.h>
#include <openvdb/math/Ray.h>
#include <openvdb/openvdb.h>

#include <boost/config.hpp>
#include <chrono>
#include <mutex>

#include "vantage/occupancy_grid.hpp"
#include "vantage/parallel.hpp"
#include "vantage/view_ray_caster.hpp"

namespace vantage::experiments {

namespace {

class OpenVdbPeer final : public VdbPeer {
 public:
  explicit OpenVdbPeer(const WorldModel& map);
  void scoreBatch(const std::vector<View>& views, const CameraModel& camera, double occupied, const Box3d& target_box,
                  const GaussianKernel& kernel, std::vector<double>& scores, int threads) const override;
  double memoryMiB() const override { return double(grid_->memUsage()) / (1 << 20); }
  double buildSeconds() const override { return build_s_; }
  std::size_t activeVoxels() const override { return std::size_t(grid_->activeVoxelCount()); }

 private:
  openvdb::FloatGrid::Ptr grid_;
  double res_ = 0;
  double build_s_ = 0;
};

OpenVdbPeer::OpenVdbPeer(const WorldModel& map) {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
  const auto t = std::chrono::steady_clock::now();
  const octomap::OcTree& tree = map.octree();
  res_ = tree.getResolution();
  grid_ = openvdb::FloatGrid::create(0.5f);
  // Index space: voxel (i, j, k) is OctoMap's key minus its offset, spanning [i, i + 1) x ... in
  // units of the resolution — the cells math::DDA walks (it floors the ray's position).
  openvdb::FloatGrid::Accessor acc = grid_->getAccessor();
  const unsigned depth = tree.getTreeDepth();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const octomap::OcTreeKey k = it.getIndexKey();
    const openvdb::Coord lo(static_cast<int>(k[0]) - kOctoMapKeyOffset, static_cast<int>(k[1]) - kOctoMapKeyOffset,
                            static_cast<int>(k[2]) - kOctoMapKeyOffset);
    const float p = float(it->getOccupancy());
    const int cells = 1 << (depth - it.getDepth());
    if (cells == 1)
      acc.setValue(lo, p);
    else
      grid_->tree().fill(openvdb::CoordBBox(lo, lo.offsetBy(cells - 1)), p, true);
  }
  build_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

void OpenVdbPeer::scoreBatch(const std::vector<View>& views, const CameraModel& camera, double occupied,
                             const Box3d& target, const GaussianKernel& kernel0, std::vector<double>& scores,
                             int threads) const {
  using RayT = openvdb::math::Ray<double>;
  const std::vector<Eigen::Vector3d> rays = camera.subsampledRays();
  const double inv_res = 1.0 / res_, near = camera.near_m, far = camera.far_m;
  const float occ = float(occupied);
  scores.assign(views.size(), 0.0);
  parallelFor(views.size(), threads, [&](std::size_t b, std::size_t e) {
    openvdb::FloatGrid::ConstAccessor acc = grid_->getConstAccessor();  // one per thread
    for (std::size_t i = b; i < e; ++i) {
      GaussianKernel kernel = kernel0;
      const Pose T = views[i].T_world_camera();
      const Eigen::Matrix3d R = T.linear();
      const Eigen::Vector3d o = T.translation();
      const openvdb::Vec3d eye(o.x() * inv_res, o.y() * inv_res, o.z() * inv_res);
      double total = 0.0;
      for (const Eigen::Vector3d& ray : rays) {
        const Eigen::Vector3d dir = R * ray;  // z = 1 in the camera: the parameter is the depth
        double t0, t1;
        if (!clipRayToBox(target, o, dir, near, far, t0, t1)) continue;
        // Both scaled by 1 / res: the ray's parameter stays the depth in metres.
        const RayT r(eye, openvdb::Vec3d(dir.x() * inv_res, dir.y() * inv_res, dir.z() * inv_res), 0.0, t1);
        openvdb::math::DDA<RayT, 0> dda(r, 0.0);
        kernel.beginRay();
        bool stopped = false;
        while (dda.time() < t1 - 1e-9) {  // a cell entered at the box's far face (rounding) is outside
          const openvdb::Coord ijk = dda.voxel();
          dda.step();
          const float p = acc.getValue(ijk);
          total += kernel.cell(kNoCell, p, dda.time() > t0 + 1e-9);
          if (p > occ) {
            stopped = true;
            break;
          }
        }
        total += kernel.endRay(stopped);
      }
      scores[i] = kernel.finishView(total);
    }
  });
}

}  // namespace

// What makeVdbPeer (bench.cpp) looks up in this module.
extern "C" BOOST_SYMBOL_EXPORT VdbPeer* vantage_make_vdb_peer(const WorldModel& map) { return new OpenVdbPeer(map); }

}  // namespace vantage::experiments
