#pragma once
// Dense snapshot of the map over a box, and Amanatides-Woo traversal with a per-voxel kernel.
// This is the hot path of every ray-casting scorer: no allocation and no virtual call per ray or
// voxel; kernels are templates inlined into the traversal.
#if defined(__SSE2__)
#include <immintrin.h>
#endif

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
  OccupiedAndUniform,  ///< both: Occupied in front of the target, Uniform inside it (the sums of kSumsRuns kernels)
};

/// Whether a traversal clips its segment to the grid (Clip), or its caller knows both ends lie
/// strictly inside the grid's bounds (Inside: the clip would change nothing, and it cost the
/// Gaussian sweep 7 %).
enum class Segment { Clip, Inside };

/// How a traversal picks the axis it steps along (detail::walkCells): with masks, with branches,
/// or by the snapshot's size (masks up to OccupancyGrid::kCacheResidentCells). Every way visits
/// the same cells with the same t's.
enum class Walk { BySize, Masks, Branches };

namespace detail {
/// floor(x / res), bit for bit as the division gives it, mostly without dividing: x * (1 / res)
/// differs from the rounded quotient by a few ulps, so where it lies farther than 1e-6 from an
/// integer both floor alike; only a point that close to a cell face pays the division.
inline double floorOfQuotient(double x, double res, double inv_res) {
  const double y = x * inv_res, f = std::floor(y), frac = y - f;
  return frac > 1e-6 && frac < 1.0 - 1e-6 ? f : std::floor(x / res);
}
/// The cell of a grid of `n` cells of size `res` from `lo` that contains `p`, clamped into it.
inline void cellOf(const Eigen::Vector3d& lo, double res, double inv_res, const int n[3], const Eigen::Vector3d& p,
                   int c[3]) {
  for (int a = 0; a < 3; ++a) {
    c[a] = static_cast<int>(floorOfQuotient(p[a] - lo[a], res, inv_res));
    c[a] = c[a] < 0 ? 0 : (c[a] >= n[a] ? n[a] - 1 : c[a]);
  }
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
  /// computeClearances(): the first in clearance(), the second over the cells of `over` only
  /// (grown by a cell) and as if nothing lay outside them, in uniformClearanceAt(): what leaps
  /// that stay inside `over` need.
  const std::vector<float>& clearance() const { return clearance_; }
  Clearance clearanceKind() const { return kind_; }
  void computeClearance(float occupied, int threads = 1);
  void computeUniformClearance(float occupied, int threads = 1);
  void computeClearances(float occupied, const Box3d& over, int threads = 1);
  void dropClearance() { clearance_ = {}, dropUniform(), kind_ = Clearance::None; }
  /// The uniform clearance of cell `c` (computeClearances()); 0 outside the cells it covers.
  float uniformClearanceAt(const int c[3]) const {
    const int x = c[0] - ulo_[0], y = c[1] - ulo_[1], z = c[2] - ulo_[2];
    if (unsigned(x) >= unsigned(un_[0]) || unsigned(y) >= unsigned(un_[1]) || unsigned(z) >= unsigned(un_[2]))
      return 0.0f;
    return uniform_[(std::size_t(z) * un_[1] + y) * un_[0] + x];
  }
  /// Cells computeClearances()'s uniform field holds.
  std::size_t uniformClearanceCells() const { return uniform_.size(); }
  /// The cell containing `p`, clamped into the grid, as coordinates.
  void cellAt(const Eigen::Vector3d& p, int c[3]) const {
    const int n[3] = {nx_, ny_, nz_};
    detail::cellOf(origin_, res_, inv_res_, n, p, c);
  }
  /// Index of the cell containing `p`, clamped into the grid.
  std::size_t cellIndexAt(const Eigen::Vector3d& p) const {
    int c[3];
    cellAt(p, c);
    return index(c[0], c[1], c[2]);
  }

  /// Walks the cells the segment origin + t*dir, t in [t_begin, t_end], passes through, in order,
  /// calling `kernel(cell_index, p_occupied, t_enter, t_exit)`, or with the cell's coordinates
  /// after these where it takes them; it returns false to stop the ray.
  /// `dir` need not be unit length; t is in units of |dir|. Cells outside the grid are skipped.
  template <class Kernel>
  void traverse(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_begin, double t_end,
                Kernel&& kernel) const {
    traverse(origin, RayDirection(dir, res_), t_begin, t_end, kernel);
  }
  /// Snapshots up to this many cells (128 MiB of probabilities) walk with masks, larger ones
  /// with branches (Walk::BySize; detail::walkCells says why).
  static constexpr std::size_t kCacheResidentCells = std::size_t(32) << 20;
  /// The same, with the direction's terms computed by the caller (at this grid's resolution).
  template <Walk kWalk = Walk::BySize, class Kernel>
  void traverse(const Eigen::Vector3d& origin, const RayDirection& ray, double t_begin, double t_end, Kernel&& kernel,
                Segment segment = Segment::Clip) const;
  bool cacheResident() const { return p_.size() <= kCacheResidentCells; }

 private:
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double res_ = 1.0, inv_res_ = 1.0;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<float> p_;
  void fillClearance(float occupied, int threads, std::vector<float>& field) const;
  // Over the cells [lo, lo + n) alone (the field x fastest).
  void fillUniformClearance(float occupied, int threads, const int lo[3], const int n[3],
                            std::vector<float>& field) const;
  // Also empties the cells uniformClearanceAt() covers, so that it reads 0 everywhere.
  void dropUniform() { uniform_ = {}, un_[0] = un_[1] = un_[2] = 0; }
  std::vector<float> clearance_, uniform_;
  int ulo_[3] = {0, 0, 0}, un_[3] = {0, 0, 0};
  Clearance kind_ = Clearance::None;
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
/// Where a walk of the segment [t, t1] finds the cell it starts in: a hair past t, so that a
/// segment starting exactly on a cell face (a box aligned with the map) starts in the cell behind
/// the face. Every count of the cells between two points of a ray (the leaps) finds both cells
/// here, as the walk it stands for would, or it could be a cell off.
inline Eigen::Vector3d segmentStart(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t, double t1) {
  return origin + dir * (t + std::min(1e-9, 0.5 * (t1 - t)));
}
/// The cells a walk, stepping one axis at a time, crosses from cell `a` (counted) to cell `b` (not).
inline int axisDistance(const int a[3], const int b[3]) {
  return std::abs(b[0] - a[0]) + std::abs(b[1] - a[1]) + std::abs(b[2] - a[2]);
}
/// A traversal's kernel on one cell: with the cell's coordinates where it takes them (seven
/// arguments), else without (four).
template <class Kernel>
[[gnu::always_inline]] inline bool visitCell(Kernel& kernel, std::size_t idx, float p, double t_enter, double t_exit,
                                             int cx, int cy, int cz) {
  if constexpr (std::is_invocable_v<Kernel&, std::size_t, float, double, double, int, int, int>)
    return kernel(idx, p, t_enter, t_exit, cx, cy, cz);
  else
    return kernel(idx, p, t_enter, t_exit);
}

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
                          Segment segment, CellWalk& w) {
  const Eigen::Vector3d& dir = ray.dir;
  if (segment == Segment::Inside) {
    if (t_begin > t_end) return false;
    w.t0 = t_begin, w.t1 = t_end;
  } else {
    const Box3d bounds(lo, lo + res * Eigen::Vector3d(n[0], n[1], n[2]));
    if (!clipRayToBox(bounds, origin, dir, ray.inv, t_begin, t_end, w.t0, w.t1)) return false;
  }
  cellOf(lo, res, inv_res, n, segmentStart(origin, dir, w.t0, w.t1), w.cell);
  for (int a = 0; a < 3; ++a) {
    const int c = w.cell[a];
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

/// The walk's per-axis arithmetic without branches: a boundary parameter in an SSE2 lane, a
/// comparison as an all-ones mask (SSE4.1 blends where the build has them); plain doubles and
/// bools elsewhere (the same values).
namespace lane {
#if defined(__SSE2__)
using D = __m128d;
using M = __m128d;
inline D make(double x) { return _mm_set_sd(x); }
inline double value(D x) { return _mm_cvtsd_f64(x); }
inline M less(D a, D b) { return _mm_cmplt_sd(a, b); }
inline M both(M a, M b) { return _mm_and_pd(a, b); }
inline M notFirst(M a, M b) { return _mm_andnot_pd(a, b); }  ///< !a && b
inline D least(D a, D b, D c) { return _mm_min_sd(_mm_min_sd(a, b), c); }
inline int bits(M m) { return -(_mm_movemask_pd(m) & 1); }  ///< -1 or 0
#if defined(__SSE4_1__)
/// Where x_lt_y: !(x < z), else !(y < z) (a blend shortens the walk's chain of dependent steps).
inline M zFirst(D x, D y, D z, M x_lt_y) { return _mm_blendv_pd(_mm_cmpnlt_sd(y, z), _mm_cmpnlt_sd(x, z), x_lt_y); }
inline D advance(D t, D delta, M m) { return _mm_blendv_pd(t, _mm_add_sd(t, delta), m); }
#else
inline M zFirst(D x, D y, D z, M x_lt_y) {
  const M xz = _mm_cmplt_sd(x, z), yz = _mm_cmplt_sd(y, z);
  return _mm_andnot_pd(_mm_or_pd(_mm_and_pd(x_lt_y, xz), _mm_andnot_pd(x_lt_y, yz)),
                       _mm_castsi128_pd(_mm_set1_epi32(-1)));
}
inline D advance(D t, D delta, M m) { return _mm_add_sd(t, _mm_and_pd(delta, m)); }  // + 0 keeps t
#endif
#else
using D = double;
using M = bool;
inline D make(double x) { return x; }
inline double value(D x) { return x; }
inline M less(D a, D b) { return a < b; }
inline M both(M a, M b) { return a && b; }
inline M notFirst(M a, M b) { return !a && b; }
inline D least(D a, D b, D c) { return std::min(std::min(a, b), c); }
inline int bits(M m) { return -int(m); }
inline M zFirst(D x, D y, D z, M x_lt_y) { return x_lt_y ? !(x < z) : !(y < z); }
inline D advance(D t, D delta, M m) { return m ? t + delta : t; }
#endif
}  // namespace lane

/// Steps `w` through its cells up to t1: visit(t_enter, t_exit, cx, cy, cz) for the cell it is
/// in (false stops the walk), then moved(mx, my, mz, cx, cy, cz) once it has stepped into a cell
/// inside `n`, the m's -1 on the axis it stepped along and 0 on the others. Both ways below visit
/// the same cells with the same t's:
/// - kBranchless: which face comes first is as good as random from step to step, and as branches
///   its mispredictions cost the Gaussian sweep a tenth; the axis is a mask of compares instead,
///   and it selects what moves.
/// - branches: where the cells do not fit in the caches. On a 575 MiB snapshot the masks made a
///   view 1.7x slower (bench scale's 10 m target; the 153 MiB and smaller ones 0.6-1.0x); why is
///   not measured (a guess: fewer steps fit in the processor's window, so fewer misses overlap).
/// The walk's state lives in registers: kept in w's arrays and indexed by the axis, each step
/// waited on the last one's store (OctoMap's walk, the same change: 10.6 to 3.2 ns a step).
/// Inlined into its caller, as is OccupancyGrid::traverse: out of line, what a kernel keeps (the
/// view's sum, the step count, the cell index) lived behind the lambdas' references, and every
/// step stored and loaded it again (bench eval's sweep at 1 thread 1.45 -> 1.24 s).
template <bool kBranchless, class Visit, class Moved>
[[gnu::always_inline]] inline void walkCells(const CellWalk& w, const int n[3], Visit&& visit, Moved&& moved) {
  double t = w.t0;
  const double t1 = w.t1;
  // A cell entered at t1 (up to rounding of the boundary sums) has no length inside the segment.
  const double t_stop = t1 - 1e-9;
  int cx = w.cell[0], cy = w.cell[1], cz = w.cell[2];
  // Copies of what the walk only reads: through `w` and `n` every store of a kernel could alias
  // them, and they would be loaded again each step.
  const int sx = w.step[0], sy = w.step[1], sz = w.step[2];
  const unsigned lx = unsigned(n[0]), ly = unsigned(n[1]), lz = unsigned(n[2]);
  if constexpr (kBranchless) {
    lane::D nx = lane::make(w.t_next[0]), ny = lane::make(w.t_next[1]), nz = lane::make(w.t_next[2]);
    const lane::D dx = lane::make(w.t_delta[0]), dy = lane::make(w.t_delta[1]), dz = lane::make(w.t_delta[2]);
    while (t < t_stop) {
      // The axis whose face comes first is where the ray leaves this cell: x only when strictly
      // first, else y only when strictly before z, else z.
      const lane::M x_before_y = lane::less(nx, ny);
      const lane::M ax = lane::both(x_before_y, lane::less(nx, nz));
      const lane::M ay = lane::notFirst(x_before_y, lane::less(ny, nz));
      const lane::M az = lane::zFirst(nx, ny, nz, x_before_y);
      // The first face is the least of the three (ties hold equal values).
      const double next = lane::value(lane::least(nx, ny, nz));
      if (!visit(t, next < t1 ? next : t1, cx, cy, cz)) return;
      t = next;
      const int mx = lane::bits(ax), my = lane::bits(ay), mz = lane::bits(az);
      cx += sx & mx;
      cy += sy & my;
      cz += sz & mz;
      if (unsigned(cx) >= lx || unsigned(cy) >= ly || unsigned(cz) >= lz) return;
      moved(mx, my, mz, cx, cy, cz);
      nx = lane::advance(nx, dx, ax);
      ny = lane::advance(ny, dy, ay);
      nz = lane::advance(nz, dz, az);
    }
  } else {
    double nx = w.t_next[0], ny = w.t_next[1], nz = w.t_next[2];
    const double dx = w.t_delta[0], dy = w.t_delta[1], dz = w.t_delta[2];
    // Leaves the cell through the face at `next`; false when the walk ends.
    const auto leave = [&](int mx, int my, int mz, double& next, double delta, int& cell, int step, unsigned limit) {
      if (!visit(t, next < t1 ? next : t1, cx, cy, cz)) return false;
      t = next;
      cell += step;
      if (unsigned(cell) >= limit) return false;
      moved(mx, my, mz, cx, cy, cz);
      next += delta;
      return true;
    };
    while (t < t_stop) {  // the same rule as above
      const bool go = nx < ny ? (nx < nz ? leave(-1, 0, 0, nx, dx, cx, sx, lx) : leave(0, 0, -1, nz, dz, cz, sz, lz))
                              : (ny < nz ? leave(0, -1, 0, ny, dy, cy, sy, ly) : leave(0, 0, -1, nz, dz, cz, sz, lz));
      if (!go) return;
    }
  }
}
}  // namespace detail

template <Walk kWalk, class Kernel>
[[gnu::always_inline]] inline void OccupancyGrid::traverse(const Eigen::Vector3d& origin, const RayDirection& ray,
                                                           double t_begin, double t_end, Kernel&& kernel,
                                                           Segment segment) const {
  const int limit[3] = {nx_, ny_, nz_};
  detail::CellWalk w;
  if (!detail::startCellWalk(origin_, res_, inv_res_, limit, origin, ray, t_begin, t_end, segment, w)) return;
  // The linear index moves by a fixed stride per axis step: no multiplication per voxel.
  const std::ptrdiff_t stride[3] = {w.step[0], w.step[1] * std::ptrdiff_t(nx_), w.step[2] * std::ptrdiff_t(nx_) * ny_};
  std::size_t idx = index(w.cell[0], w.cell[1], w.cell[2]);
  const float* p = p_.data();
  const auto visit = [&](double t_enter, double t_exit, int cx, int cy, int cz) {
    return detail::visitCell(kernel, idx, p[idx], t_enter, t_exit, cx, cy, cz);
  };
  const auto moved = [&](int mx, int my, int mz, int, int, int) {
    idx += (stride[0] & mx) | (stride[1] & my) | (stride[2] & mz);
  };
  // Both ways inlined in one caller made its code larger and the Gaussian sweep 5 % slower, so
  // the ray caster picks one per batch.
  if (kWalk == Walk::Masks || (kWalk == Walk::BySize && cacheResident()))
    detail::walkCells<true>(w, limit, visit, moved);
  else
    detail::walkCells<false>(w, limit, visit, moved);
}

}  // namespace vantage
