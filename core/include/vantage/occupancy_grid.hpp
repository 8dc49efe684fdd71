#pragma once
// Dense snapshot of the map over a box, and Amanatides-Woo traversal with a per-voxel kernel.
// This is the hot path of every ray-casting scorer: no allocation and no virtual call per ray or
// voxel; kernels are templates inlined into the traversal.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "vantage/geometry.hpp"

namespace vantage {

class WorldModel;

/// The cell index kernels get for a cell outside the snapshot (or from a sparse one).
constexpr std::size_t kNoCell = ~std::size_t(0);

/// What a snapshot's clearance field holds, for empty-space skipping in front of the target.
enum class Clearance {
  None,      ///< no field: every ray walks every cell
  Occupied,  ///< distance to the nearest cell above the occupancy threshold (kernels that ignore uncounted cells)
  Uniform,   ///< distance to the nearest cell of another probability or above the threshold (the visibility gains)
};

namespace detail {
/// floor(x / res), bit for bit as the division gives it, mostly without dividing: x * (1 / res)
/// differs from the rounded quotient by a few ulps, so where it lies farther than 1e-6 from an
/// integer both floor alike; only a point that close to a cell face pays the division.
inline double floorOfQuotient(double x, double res, double inv_res) {
  const double y = x * inv_res, f = std::floor(y), frac = y - f;
  return frac > 1e-6 && frac < 1.0 - 1e-6 ? f : std::floor(x / res);
}
}  // namespace detail

/// The terms of a ray's cell walk that depend on its direction alone, at a grid resolution: views
/// of one orientation share them (an exhaustive grid's views all have their seed's), so a caller
/// may compute them once per ray of the camera instead of once per ray cast.
struct RayDirection {
  RayDirection() = default;
  RayDirection(const Eigen::Vector3d& d, double res) : dir(d), inv(d.cwiseInverse()) {
    for (int a = 0; a < 3; ++a)
      t_delta[a] = dir[a] > 0.0 ? res / dir[a] : dir[a] < 0.0 ? -res / dir[a] : std::numeric_limits<double>::infinity();
  }
  Eigen::Vector3d dir, inv;  ///< inv: dir.cwiseInverse(), for the slab tests
  double t_delta[3];         ///< how far apart its crossings of one axis' cell faces are
};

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

  /// Per cell, a distance in cells (centre to centre) for empty-space skipping; what it measures
  /// is clearanceKind(). computeClearance(): to the nearest cell with P > `occupied`.
  /// computeUniformClearance(): at most the distance to the nearest cell whose P differs from this
  /// one's or exceeds `occupied`, so every cell nearer holds this cell's P. Empty before either.
  const std::vector<float>& clearance() const { return clearance_; }
  Clearance clearanceKind() const { return clearance_kind_; }
  void computeClearance(float occupied, int threads = 1);
  void computeUniformClearance(float occupied, int threads = 1);
  void dropClearance() { clearance_ = {}, clearance_kind_ = Clearance::None; }
  /// The cell containing `p`, clamped into the grid, as coordinates.
  void cellAt(const Eigen::Vector3d& p, int c[3]) const {
    const int n[3] = {nx_, ny_, nz_};
    for (int a = 0; a < 3; ++a) {
      c[a] = static_cast<int>(detail::floorOfQuotient(p[a] - origin_[a], res_, inv_res_));
      c[a] = c[a] < 0 ? 0 : (c[a] >= n[a] ? n[a] - 1 : c[a]);
    }
  }
  /// Index of the cell containing `p`, clamped into the grid.
  std::size_t cellIndexAt(const Eigen::Vector3d& p) const {
    int c[3];
    cellAt(p, c);
    return index(c[0], c[1], c[2]);
  }

  /// Walks the cells the segment origin + t*dir, t in [t_begin, t_end], passes through, in order,
  /// calling `kernel(cell_index, p_occupied, t_enter, t_exit)`; it returns false to stop the ray.
  /// `dir` need not be unit length; t is in units of |dir|. Cells outside the grid are skipped.
  template <class Kernel>
  void traverse(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_begin, double t_end,
                Kernel&& kernel) const {
    traverse(origin, RayDirection(dir, res_), t_begin, t_end, kernel);
  }
  /// The same, with the direction's terms computed by the caller (at this grid's resolution).
  template <class Kernel>
  void traverse(const Eigen::Vector3d& origin, const RayDirection& ray, double t_begin, double t_end,
                Kernel&& kernel) const;

 private:
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double res_ = 1.0, inv_res_ = 1.0;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<float> p_;
  std::vector<float> clearance_;
  Clearance clearance_kind_ = Clearance::None;
  std::uint64_t revision_ = 0;
};

/// Slab test: the parameter interval [t0, t1] where origin + t*dir is inside `box`, clipped to
/// [t_min, t_max]. Returns false when the ray misses the box. `inv` is dir.cwiseInverse() (a ray
/// clipped to several boxes divides once).
inline bool clipRayToBox(const Box3d& box, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                         const Eigen::Vector3d& inv, double t_min, double t_max, double& t0, double& t1) {
  t0 = t_min;
  t1 = t_max;
  for (int a = 0; a < 3; ++a) {
    if (dir[a] == 0.0) {
      if (origin[a] < box.min()[a] || origin[a] > box.max()[a]) return false;
      continue;
    }
    double ta = (box.min()[a] - origin[a]) * inv[a];
    double tb = (box.max()[a] - origin[a]) * inv[a];
    if (ta > tb) std::swap(ta, tb);
    if (ta > t0) t0 = ta;
    if (tb < t1) t1 = tb;
    if (t0 > t1) return false;
  }
  return true;
}
inline bool clipRayToBox(const Box3d& box, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_min,
                         double t_max, double& t0, double& t1) {
  return clipRayToBox(box, origin, dir, dir.cwiseInverse(), t_min, t_max, t0, t1);
}

namespace detail {
/// Amanatides-Woo state of a segment through a grid of `n` cells of size `res` from `lo`: the
/// cell it starts in, the step per axis, where it crosses the next boundary on each axis and how
/// far apart those crossings are, and the segment [t0, t1] clipped to the grid.
struct CellWalk {
  int cell[3], step[3];
  double t_next[3], t_delta[3];
  double t0, t1;
};

/// False when the segment misses the grid. Shared by the dense and the sparse snapshot, so that
/// both visit the same cells with the same entry and exit parameters.
inline bool startCellWalk(const Eigen::Vector3d& lo, double res, double inv_res, const int n[3],
                          const Eigen::Vector3d& origin, const RayDirection& ray, double t_begin, double t_end,
                          CellWalk& w) {
  const Eigen::Vector3d& dir = ray.dir;
  const Box3d bounds(lo, lo + res * Eigen::Vector3d(n[0], n[1], n[2]));
  if (!clipRayToBox(bounds, origin, dir, ray.inv, t_begin, t_end, w.t0, w.t1)) return false;
  // Start cell: the point a hair inside the clipped segment, so that a segment starting exactly
  // on a cell face (a box aligned with the map) starts in the cell behind the face.
  const Eigen::Vector3d start = origin + dir * (w.t0 + std::min(1e-9, 0.5 * (w.t1 - w.t0)));
  for (int a = 0; a < 3; ++a) {
    int c = static_cast<int>(floorOfQuotient(start[a] - lo[a], res, inv_res));
    if (c < 0) c = 0;
    if (c >= n[a]) c = n[a] - 1;
    w.cell[a] = c;
    w.t_delta[a] = ray.t_delta[a];
    if (dir[a] > 0.0) {
      w.step[a] = 1;
      w.t_next[a] = (lo[a] + (c + 1) * res - origin[a]) / dir[a];
    } else if (dir[a] < 0.0) {
      w.step[a] = -1;
      w.t_next[a] = (lo[a] + c * res - origin[a]) / dir[a];
    } else {
      w.step[a] = 0;
      w.t_next[a] = std::numeric_limits<double>::infinity();
    }
  }
  return true;
}

/// Steps `w` through its cells up to t1: visit(t_enter, t_exit, cx, cy, cz) for the cell it is
/// in (false stops the walk), then moved(axis, cx, cy, cz) once it has stepped along `axis` into
/// a cell inside `n`. The walk's state lives in registers, one branch per axis: kept in w's
/// arrays and indexed by the axis, each step waited on the last one's store (OctoMap's walk, the
/// same change: 10.6 to 3.2 ns a step).
/// Inlined into its caller, as is OccupancyGrid::traverse: out of line, what a kernel keeps (the
/// view's sum, the step count, the cell index) lived behind the lambdas' references, and every
/// step stored and loaded it again (bench eval's sweep at 1 thread 1.45 -> 1.24 s).
template <class Visit, class Moved>
[[gnu::always_inline]] inline void walkCells(const CellWalk& w, const int n[3], Visit&& visit, Moved&& moved) {
  double t = w.t0;
  const double t1 = w.t1;
  // A cell entered at t1 (up to rounding of the boundary sums) has no length inside the segment.
  const double t_stop = t1 - 1e-9;
  int cx = w.cell[0], cy = w.cell[1], cz = w.cell[2];
  double nx = w.t_next[0], ny = w.t_next[1], nz = w.t_next[2];
  // Copies of what the walk only reads: through `w` and `n` every store of a kernel could alias
  // them, and they would be loaded again each step.
  const int step[3] = {w.step[0], w.step[1], w.step[2]}, limit[3] = {n[0], n[1], n[2]};
  const double delta[3] = {w.t_delta[0], w.t_delta[1], w.t_delta[2]};
  // Leaves the cell through the boundary at `next` on axis A; false when the walk ends.
  const auto leave = [&](auto axis, double& next, int& cell) {
    constexpr int A = decltype(axis)::value;
    if (!visit(t, next < t1 ? next : t1, cx, cy, cz)) return false;
    t = next;
    cell += step[A];
    if (cell < 0 || cell >= limit[A]) return false;
    moved(A, cx, cy, cz);
    next += delta[A];
    return true;
  };
  using X = std::integral_constant<int, 0>;
  using Y = std::integral_constant<int, 1>;
  using Z = std::integral_constant<int, 2>;
  while (t < t_stop) {
    // The axis whose boundary comes first is where the ray leaves this cell (x only when
    // strictly first, else y only when strictly before z).
    const bool go = nx < ny ? (nx < nz ? leave(X{}, nx, cx) : leave(Z{}, nz, cz))
                            : (ny < nz ? leave(Y{}, ny, cy) : leave(Z{}, nz, cz));
    if (!go) return;
  }
}
}  // namespace detail

template <class Kernel>
[[gnu::always_inline]] inline void OccupancyGrid::traverse(const Eigen::Vector3d& origin, const RayDirection& ray,
                                                           double t_begin, double t_end, Kernel&& kernel) const {
  const int limit[3] = {nx_, ny_, nz_};
  detail::CellWalk w;
  if (!detail::startCellWalk(origin_, res_, inv_res_, limit, origin, ray, t_begin, t_end, w)) return;
  // The linear index moves by a fixed stride per axis step: no multiplication per voxel.
  const std::ptrdiff_t stride[3] = {w.step[0], w.step[1] * std::ptrdiff_t(nx_), w.step[2] * std::ptrdiff_t(nx_) * ny_};
  std::size_t idx = index(w.cell[0], w.cell[1], w.cell[2]);
  const float* p = p_.data();
  detail::walkCells(
      w, limit, [&](double t_enter, double t_exit, int, int, int) { return kernel(idx, p[idx], t_enter, t_exit); },
      [&](int a, int, int, int) { idx += stride[a]; });
}

}  // namespace vantage
