#pragma once
// The reference engine: OctoMap's own key ray and search per ray, full range. Deliberately
// straightforward; it exists to check the fast engine.
#include <octomap/OcTree.h>

#include "vantage/world_model.hpp"

namespace vantage {

/// OctoMap's key of the cell whose low corner is the origin (2^15 for its 16-level trees).
inline constexpr int kOctoMapKeyOffset = 1 << 15;

template <class Kernel>
double ViewRayCaster::scoreViewReference(const WorldModel& map, const View& view, Kernel kernel,
                                         RayCastStats* stats) const {
  const octomap::OcTree& tree = map.octree();
  const double res = tree.getResolution();
  const Pose T = view.T_world_camera();
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d o = T.translation();
  if (stats) ++stats->views;
  double total = 0.0;
  octomap::KeyRay keys;
  for (const Eigen::Vector3d& ray : rays_) {
    // Every ray of the camera, no culling; [t0, t1] is only used to decide which cells count.
    const Eigen::Vector3d dir = R * ray;
    double t0 = 0, t1 = -1;
    const bool sees_target = clipRayToBox(target_, o, dir, near_m_, far_m_, t0, t1);
    if (stats) ++stats->rays_cast;
    // The whole ray, camera to far range.
    const Eigen::Vector3d end = o + dir * far_m_;
    keys.reset();
    tree.computeRayKeys(octomap::point3d(float(o.x()), float(o.y()), float(o.z())),
                        octomap::point3d(float(end.x()), float(end.y()), float(end.z())), keys);
    if (sees_target) kernel.beginRay();
    const OccupancyGrid& g = grid_;  // only to name cells by their snapshot index
    bool stopped = false;
    for (const octomap::OcTreeKey& k : keys) {
      // The centre in double from the key (OctoMap's keyToCoord rounds it to float): a cell's
      // faces then sit on the same doubles for every compiler, and so do the entry and exit
      // distances that decide whether a touch counts (under clang the float centre moved them by
      // ~1e-8 m, past the tolerance below, and the reference scored 6,800 extra cells).
      const Eigen::Vector3d centre =
          (Eigen::Vector3d(static_cast<double>(k[0]), static_cast<double>(k[1]), static_cast<double>(k[2])) -
           Eigen::Vector3d::Constant(double(kOctoMapKeyOffset) - 0.5)) *
          res;
      const octomap::OcTreeNode* n = tree.search(k);
      const float p = n ? float(n->getOccupancy()) : 0.5f;
      if (stats) ++stats->voxel_steps;
      if (sees_target) {
        // Where the ray is inside this cell: it counts when that overlaps the box part in range.
        // A cell the ray only touches (zero length: a camera on a cell boundary, which OctoMap's
        // float key ray may put on either side, or a ray along a cell face) is not crossed; whether
        // such a touch registers depends on the last bit of a float, and it would multiply the
        // visibility behind it by a whole cell's factor.
        double te, tx;
        const Box3d cell(centre - Eigen::Vector3d::Constant(res / 2), centre + Eigen::Vector3d::Constant(res / 2));
        if (clipRayToBox(cell, o, dir, 0.0, far_m_, te, tx) && tx > te + 1e-9 && te < t1 - 1e-9) {
          std::size_t idx = kNoCell;
          const Eigen::Vector3d rel = (centre - g.origin()) / g.resolution();
          const int ix = int(std::floor(rel.x())), iy = int(std::floor(rel.y())), iz = int(std::floor(rel.z()));
          if (ix >= 0 && iy >= 0 && iz >= 0 && ix < g.nx() && iy < g.ny() && iz < g.nz()) idx = g.index(ix, iy, iz);
          total += kernel.cell(idx, p, tx > t0 + 1e-9 && target_.contains(centre));
          if (p > occupied_) stopped = true;  // ended inside the scored part of the ray
        }
      }
      if (p > occupied_) break;
    }
    if (sees_target) total += kernel.endRay(stopped);
  }
  return kernel.finishView(total);
}

}  // namespace vantage
