#pragma once
// Dense snapshot of the map over a box, and Amanatides-Woo traversal with a per-voxel kernel.
// This is the hot path of every ray-casting scorer: no allocation and no virtual call per ray or
// voxel; kernels are templates inlined into the traversal.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "vantage/geometry.hpp"

namespace vantage {

class WorldModel;

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  /// Snapshot of `map` over `region` (grown to whole cells, aligned with the map's cells).
  /// Cells never observed hold 0.5.
  OccupancyGrid(const WorldModel& map, const Box3d& region);

  float at(int ix, int iy, int iz) const { return p_[index(ix, iy, iz)]; }
  std::size_t index(int ix, int iy, int iz) const { return (static_cast<std::size_t>(iz) * ny_ + iy) * nx_ + ix; }
  const Eigen::Vector3d& origin() const { return origin_; }  ///< min corner (m)
  double resolution() const { return res_; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int nz() const { return nz_; }
  Box3d bounds() const { return Box3d(origin_, origin_ + res_ * Eigen::Vector3d(nx_, ny_, nz_)); }
  std::uint64_t revision() const { return revision_; }

  /// Per cell, the distance in cells (centre to centre) to the nearest cell with P > `occupied`,
  /// for empty-space skipping; computed by computeClearance(), empty before.
  const std::vector<float>& clearance() const { return clearance_; }
  void computeClearance(float occupied, int threads = 1);
  /// Index of the cell containing `p`, clamped into the grid.
  std::size_t cellIndexAt(const Eigen::Vector3d& p) const {
    int c[3];
    const int n[3] = {nx_, ny_, nz_};
    for (int a = 0; a < 3; ++a) {
      c[a] = static_cast<int>(std::floor((p[a] - origin_[a]) / res_));
      c[a] = c[a] < 0 ? 0 : (c[a] >= n[a] ? n[a] - 1 : c[a]);
    }
    return index(c[0], c[1], c[2]);
  }

  /// Walks the cells the segment origin + t*dir, t in [t_begin, t_end], passes through, in order,
  /// calling `kernel(cell_index, p_occupied, t_enter, t_exit)`; it returns false to stop the ray.
  /// `dir` need not be unit length; t is in units of |dir|. Cells outside the grid are skipped.
  template <class Kernel>
  void traverse(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_begin, double t_end,
                Kernel&& kernel) const;

 private:
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double res_ = 1.0;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<float> p_;
  std::vector<float> clearance_;
  std::uint64_t revision_ = 0;
};

/// Slab test: the parameter interval [t0, t1] where origin + t*dir is inside `box`, clipped to
/// [t_min, t_max]. Returns false when the ray misses the box.
inline bool clipRayToBox(const Box3d& box, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_min,
                         double t_max, double& t0, double& t1) {
  t0 = t_min;
  t1 = t_max;
  for (int a = 0; a < 3; ++a) {
    if (dir[a] == 0.0) {
      if (origin[a] < box.min()[a] || origin[a] > box.max()[a]) return false;
      continue;
    }
    const double inv = 1.0 / dir[a];
    double ta = (box.min()[a] - origin[a]) * inv;
    double tb = (box.max()[a] - origin[a]) * inv;
    if (ta > tb) std::swap(ta, tb);
    if (ta > t0) t0 = ta;
    if (tb < t1) t1 = tb;
    if (t0 > t1) return false;
  }
  return true;
}

template <class Kernel>
void OccupancyGrid::traverse(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_begin, double t_end,
                             Kernel&& kernel) const {
  double t0, t1;
  if (!clipRayToBox(bounds(), origin, dir, t_begin, t_end, t0, t1)) return;
  // Start cell: the point a hair inside the clipped segment, so that a segment starting exactly
  // on a cell face (a box aligned with the map) starts in the cell behind the face.
  const Eigen::Vector3d start = origin + dir * (t0 + std::min(1e-9, 0.5 * (t1 - t0)));
  int cell[3], step[3], limit[3] = {nx_, ny_, nz_};
  double t_next[3], t_delta[3];
  for (int a = 0; a < 3; ++a) {
    int c = static_cast<int>(std::floor((start[a] - origin_[a]) / res_));
    if (c < 0) c = 0;
    if (c >= limit[a]) c = limit[a] - 1;
    cell[a] = c;
    if (dir[a] > 0.0) {
      step[a] = 1;
      t_delta[a] = res_ / dir[a];
      t_next[a] = (origin_[a] + (c + 1) * res_ - origin[a]) / dir[a];
    } else if (dir[a] < 0.0) {
      step[a] = -1;
      t_delta[a] = -res_ / dir[a];
      t_next[a] = (origin_[a] + c * res_ - origin[a]) / dir[a];
    } else {
      step[a] = 0;
      t_delta[a] = std::numeric_limits<double>::infinity();
      t_next[a] = std::numeric_limits<double>::infinity();
    }
  }
  // The linear index moves by a fixed stride per axis step: no multiplication per voxel.
  const std::ptrdiff_t stride[3] = {step[0], step[1] * std::ptrdiff_t(nx_), step[2] * std::ptrdiff_t(nx_) * ny_};
  std::size_t idx = index(cell[0], cell[1], cell[2]);
  const float* p = p_.data();
  double t = t0;
  // A cell entered at t1 (up to rounding of the boundary sums) has no length inside the segment.
  const double t_stop = t1 - 1e-9;
  while (t < t_stop) {
    // The axis whose boundary comes first is where the ray leaves this cell.
    const int a = (t_next[0] < t_next[1]) ? (t_next[0] < t_next[2] ? 0 : 2) : (t_next[1] < t_next[2] ? 1 : 2);
    const double t_exit = t_next[a] < t1 ? t_next[a] : t1;
    if (!kernel(idx, p[idx], t, t_exit)) return;
    t = t_next[a];
    cell[a] += step[a];
    if (cell[a] < 0 || cell[a] >= limit[a]) return;
    idx += stride[a];
    t_next[a] += t_delta[a];
  }
}

}  // namespace vantage
