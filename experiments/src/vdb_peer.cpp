#include "vdb_peer.hpp"

#include <octomap/OcTree.h>
#include <openvdb/math/DDA.h>
#include <openvdb/math/Ray.h>
#include <openvdb/openvdb.h>

#include <chrono>
#include <mutex>

#include "vantage/occupancy_grid.hpp"
#include "vantage/parallel.hpp"
#include "vantage/view_ray_caster.hpp"

namespace vantage::experiments {

struct VdbPeer::Impl {
  openvdb::FloatGrid::Ptr grid;
  double res = 0;
};

VdbPeer::VdbPeer(const WorldModel& map) : impl_(std::make_unique<Impl>()) {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
  const auto t = std::chrono::steady_clock::now();
  const octomap::OcTree& tree = map.octree();
  impl_->res = tree.getResolution();
  impl_->grid = openvdb::FloatGrid::create(0.5f);
  // Index space: voxel (i, j, k) is OctoMap's key minus its offset, spanning [i, i + 1) x ... in
  // units of the resolution — the cells math::DDA walks (it floors the ray's position).
  openvdb::FloatGrid::Accessor acc = impl_->grid->getAccessor();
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
      impl_->grid->tree().fill(openvdb::CoordBBox(lo, lo.offsetBy(cells - 1)), p, true);
  }
  build_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

VdbPeer::~VdbPeer() = default;

double VdbPeer::memoryMiB() const { return double(impl_->grid->memUsage()) / (1 << 20); }
std::size_t VdbPeer::activeVoxels() const { return std::size_t(impl_->grid->activeVoxelCount()); }

void VdbPeer::scoreBatch(const std::vector<View>& views, const CameraModel& camera, double occupied,
                         const Box3d& target, const GaussianKernel& kernel0, std::vector<double>& scores,
                         int threads) const {
  using RayT = openvdb::math::Ray<double>;
  const std::vector<Eigen::Vector3d> rays = camera.subsampledRays();
  const double inv_res = 1.0 / impl_->res, near = camera.near_m, far = camera.far_m;
  const float occ = float(occupied);
  scores.assign(views.size(), 0.0);
  parallelFor(views.size(), threads, [&](std::size_t b, std::size_t e) {
    openvdb::FloatGrid::ConstAccessor acc = impl_->grid->getConstAccessor();  // one per thread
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

}  // namespace vantage::experiments
