#pragma once
// The traversal engine every ray-casting scorer uses.
//
// Per batch: a snapshot of the map over the region the rays can reach (the target volume and the
// views; cached by map revision) — dense, or, where a dense one would pass denseLimit() (a site at
// a fine resolution), sparse blocks of what the map knows (leaping only over its blocks of one
// value; the same scores). Per view: only the rays whose pixels can see the target volume — the
// image rectangle bounding the projection of its 8 corners, then an exact slab test
// per ray. Per ray: Amanatides-Woo traversal from the camera to where the ray leaves the target
// volume (or the far range), stopped by the first cell with P > occupied_threshold, also outside
// the target. Each worker keeps the rays' direction terms while the views' orientation stays
// (DirectionCache). Scorers plug a per-ray kernel into it (a template: no virtual call and no
// allocation per ray or voxel).
//
// Kernel protocol (copied per view, so it may keep per-view and per-ray state):
//   void   beginRay();
//   double cell(std::size_t idx, float p, bool counted);
//            every cell the ray reaches, in order from the camera; idx: the cell in the batch's
//            snapshot grid (snapshot()), or kNoCell outside it; counted: inside the target
//            volume at a depth in [near, far]
//   double endRay(bool stopped);         // stopped: ended at a cell with P > threshold
//   double finishView(double sum);       // the view's score from the sum of the above
// Most kernels sum (finishView returns its argument); ratio-type gains normalise there.
//
// The reference engine (Engine::Reference) is the straightforward implementation kept for
// checking: OctoMap's own computeRayKeys and search per ray, over the full range, stopping at
// occupied cells. Both give the same scores up to floating-point summation order and the choice
// of neighbour where a ray runs exactly through a cell edge (tests/core/test_view_ray_caster.cpp).
#include <atomic>
#include <type_traits>
#include <vector>

#include "vantage/camera_model.hpp"
#include "vantage/geometry.hpp"
#include "vantage/occupancy_grid.hpp"
#include "vantage/parallel.hpp"
#include "vantage/sparse_occupancy_grid.hpp"
#include "vantage/world_model.hpp"

namespace vantage {

/// A kernel declaring `static constexpr bool kCountedOnly = true` ignores cells that are not
/// counted (outside the target or the range): the engine may then skip empty space in front of
/// the target volume instead of handing it every cell (same scores, fewer voxel steps).
template <class K, class = void>
struct CountedOnly : std::false_type {};
template <class K>
struct CountedOnly<K, std::void_t<decltype(K::kCountedOnly)>> : std::bool_constant<K::kCountedOnly> {};

/// A kernel declaring `static constexpr bool kPassesUncounted = true` adds nothing for the cells a
/// ray crosses before its first counted one and keeps from them only a factor on what follows
/// (the visibility gains), which `void pass(float p, int n)` applies for n such cells of
/// probability p: the engine may then leap through space of one probability in front of the
/// target (a free or an unknown region) and hand the kernel the count of cells it crossed.
template <class K, class = void>
struct PassesUncounted : std::false_type {};
template <class K>
struct PassesUncounted<K, std::void_t<decltype(K::kPassesUncounted)>> : std::bool_constant<K::kPassesUncounted> {};

/// A kernel declaring `static constexpr bool kSumsRuns = true` (and kCountedOnly) adds for a
/// counted cell a value of its probability alone, keeping no state from cell to cell (Eq. 4.4):
/// the engine may then leap through space of one probability inside the target as well, adding
/// that value once for every cell it crossed (detail::addRepeated: the walk's sum, bit for bit).
template <class K, class = void>
struct SumsRuns : std::false_type {};
template <class K>
struct SumsRuns<K, std::void_t<decltype(K::kSumsRuns)>> : std::bool_constant<K::kSumsRuns> {};

/// The clearance field a kernel's empty-space skipping reads; None: it walks every cell.
template <class K>
constexpr Clearance clearanceFor() {
  static_assert(!SumsRuns<K>::value || CountedOnly<K>::value, "kSumsRuns: uncounted cells must add nothing");
  if constexpr (SumsRuns<K>::value) return Clearance::OccupiedAndUniform;
  if constexpr (CountedOnly<K>::value) return Clearance::Occupied;
  if constexpr (PassesUncounted<K>::value) return Clearance::Uniform;
  return Clearance::None;
}

/// Adapts a per-voxel lambda `double(float p)` (called for counted cells only) to the kernel protocol.
template <class F>
struct VoxelKernel {
  static constexpr bool kCountedOnly = true;
  F f;
  void beginRay() {}
  double cell(std::size_t, float p, bool counted) { return counted ? f(p) : 0.0; }
  double endRay(bool) { return 0.0; }
  double finishView(double sum) { return sum; }
};
template <class F>
VoxelKernel<F> voxelKernel(F f) {
  return {f};
}

struct RayCastStats {
  std::uint64_t views = 0, rays_cast = 0, voxel_steps = 0;
};

class ViewRayCaster {
 public:
  enum class Engine { Fast, Reference };

  /// `ray_step_px` <= 0 uses the camera's own subsampling.
  void configure(const CameraModel& camera, int ray_step_px, double occupied_threshold, const Box3d& target_box,
                 Engine engine = Engine::Fast);

  /// Scores every view on `threads` workers; identical results for any thread count.
  template <class Kernel>
  void scoreBatch(const WorldModel& map, const std::vector<View>& views, std::vector<double>& scores, int threads,
                  const Kernel& kernel);

  /// The direction terms of every camera ray for the last orientation a worker scored, filled as
  /// rays are cast: a worker scoring views of one orientation one after another (an exhaustive
  /// grid's 2,744 views per seed) computes them once per ray, not once per view. One per worker.
  class DirectionCache {
   public:
    struct Ray {
      RayDirection d;
      double cells_per_t;  ///< |dir| / resolution: cells per unit of the ray's parameter
    };
    /// Forgets the rays unless `R` and `res` equal the ones they were computed for.
    void bind(const Eigen::Matrix3d& R, double res, std::size_t rays);
    /// Camera ray `k` (`camera_ray` in the camera frame) in the bound orientation.
    const Ray& get(std::size_t k, const Eigen::Vector3d& camera_ray) {
      if (stamp_[k] != generation_) {
        rays_[k] = make(R_, camera_ray, res_);
        stamp_[k] = generation_;
      }
      return rays_[k];
    }
    static Ray make(const Eigen::Matrix3d& R, const Eigen::Vector3d& camera_ray, double res) {
      const Eigen::Vector3d dir = R * camera_ray;
      return {RayDirection(dir, res), dir.norm() / res};
    }

   private:
    Eigen::Matrix3d R_ = Eigen::Matrix3d::Zero();
    double res_ = 0.0;
    std::vector<Ray> rays_;
    std::vector<std::uint32_t> stamp_;
    std::uint32_t generation_ = 0;
  };

  /// `grid`: the dense or the sparse snapshot (prepare()). `cache`: the worker's, or none.
  /// `kWalk`: how the traversals pick their axis (scoreBatch picks once per batch).
  /// `kLeapInside`: whether a kSumsRuns kernel leaps inside the target (scoreBatch: only where
  /// the target is large enough for a segment of kRunSegmentCells).
  template <class Kernel, class Grid, Walk kWalk = Walk::BySize, bool kLeapInside = SumsRuns<Kernel>::value>
  double scoreView(const Grid& grid, const View& view, Kernel kernel, RayCastStats* stats = nullptr,
                   DirectionCache* cache = nullptr) const;
  /// Cells a leap through uniform space inside the target must cross, at least, to be taken.
  static constexpr double kRunLeapCells = 4.0;
  /// Counted segments shorter than this (in cells) walk without looking for leaps there. A leap
  /// costs about as much as tens of steps (the walk starts again after it), so where uniform
  /// runs are short it loses: the 0.3 m target at 1 cm (segments of up to 78 cells) took 1.31x
  /// the time with 32 cells here, 1.03x with 64; the 10 m one 0.43x either way.
  static constexpr double kRunSegmentCells = 64.0;
  template <class Kernel>
  double scoreViewReference(const WorldModel& map, const View& view, Kernel kernel,
                            RayCastStats* stats = nullptr) const;

  /// A sparse snapshot larger than this is refused (ConfigError naming budget.memory_mb); a
  /// dense one larger than this is made sparse.
  void setMemoryBudget(double memory_mb) { memory_budget_mb_ = memory_mb; }
  /// Dense snapshots up to this size (MiB: a float of occupancy and one of clearance a cell, and
  /// one of uniform clearance a target cell for kSumsRuns kernels); larger ones are sparse.
  void setDenseLimit(double mib) { dense_limit_mib_ = mib; }
  double denseLimit() const { return dense_limit_mib_; }

  /// The clearance field dense snapshots get: unless set, the one the kernel last handed to
  /// scoreBatch() needs (clearanceFor<Kernel>()); the ray-casting scorers set it, since they may
  /// prepare a snapshot before scoring. Skipping happens only where the field is the one the
  /// kernel needs, so None turns it off (to measure it).
  void setClearance(Clearance c) { clearance_ = c, clearance_set_ = true; }
  Clearance clearance() const { return clearance_; }

  /// Builds the snapshot for `views` on `map` unless the one held still covers them for this
  /// revision of the map.
  void prepare(const WorldModel& map, const std::vector<View>& views, int threads = 1);
  /// Whether the snapshot prepare() holds is the sparse one.
  bool sparse() const { return sparse_mode_; }
  /// The dense snapshot (prepared), for scorers that keep side data per cell of it. Throws
  /// ConfigError where the snapshot is sparse: such a scorer cannot score that scene.
  const OccupancyGrid& snapshot(const WorldModel& map, const std::vector<View>& views, int threads = 1);
  const SparseOccupancyGrid& sparseSnapshot() const { return sparse_grid_; }

  Engine engine() const { return engine_; }
  /// Incremented whenever snapshot() rebuilds its grid: side data derived from it (a distance
  /// field) can be cached on this.
  std::uint64_t generation() const { return generation_; }
  const Box3d& targetBox() const { return target_; }
  /// Counters of everything scored so far (views, rays cast after culling, voxel steps).
  RayCastStats stats() const { return {n_views_.load(), n_rays_.load(), n_steps_.load()}; }
  void resetStats() { n_views_ = 0, n_rays_ = 0, n_steps_ = 0; }

 private:
  void snapTarget(double resolution);
  void computeField(int threads);
  /// Ray-grid rectangle [c0, c1] x [r0, r1] that can see the target box from `T`; false when
  /// nothing can (the box behind, beyond the range or outside the image). Conservative: the slab
  /// test decides per ray.
  bool visibleRays(const Pose& T, int& c0, int& c1, int& r0, int& r1) const;
  /// A kSumsRuns kernel's walk of one ray from t (at most t0) to t1, on a segment inside the
  /// snapshot: past t0 it leaps through cells of one probability (the uniform field), adding
  /// their value once a cell. Returns `total` with the ray's cells added.
  template <Walk kWalk, class Kernel>
  double walkRuns(const OccupancyGrid& grid, const Eigen::Vector3d& o, const DirectionCache::Ray& ray, double t,
                  double t0, double t1, Kernel& kernel, double total, bool& stopped, std::uint64_t& steps) const;

  CameraModel camera_;
  int cols_ = 0, rows_ = 0, step_ = 10;
  std::vector<Eigen::Vector3d> rays_;  // camera frame, z = 1, row-major cols_ x rows_
  double near_m_ = 0.35, far_m_ = 3.0;
  float occupied_ = 0.8f;
  Box3d raw_target_, target_;  // as given; snapped to the map's cells
  double snapped_res_ = 0.0;
  Engine engine_ = Engine::Fast;
  OccupancyGrid grid_;
  SparseOccupancyGrid sparse_grid_;
  bool have_grid_ = false, sparse_mode_ = false;
  Clearance clearance_ = Clearance::Occupied;
  bool clearance_set_ = false;
  double memory_budget_mb_ = 8192, dense_limit_mib_ = 1024;
  std::uint64_t generation_ = 0;
  mutable std::atomic<std::uint64_t> n_views_{0}, n_rays_{0}, n_steps_{0};
};

// ---------------------------------------------------------------------------------------------

template <class Kernel>
void ViewRayCaster::scoreBatch(const WorldModel& map, const std::vector<View>& views, std::vector<double>& scores,
                               int threads, const Kernel& kernel) {
  if (!clearance_set_) clearance_ = clearanceFor<Kernel>();
  prepare(map, views, threads);
  if (engine_ == Engine::Reference) {
    // The reference reads OctoMap; the dense grid (if any) only names cells for kernels.
    parallelFor(views.size(), threads, [&](std::size_t b, std::size_t e) {
      RayCastStats st;
      for (std::size_t i = b; i < e; ++i) scores[i] = scoreViewReference(map, views[i], kernel, &st);
      n_views_ += st.views, n_rays_ += st.rays_cast, n_steps_ += st.voxel_steps;
    });
    return;
  }
  // Where no segment through the target can be long enough to leap in, the walk without the
  // leaps: only there, the code they add cost the thesis sweep 5 %.
  const bool leap = SumsRuns<Kernel>::value && target_.sizes().norm() / grid_.resolution() >= kRunSegmentCells;
  parallelFor(views.size(), threads, [&](std::size_t b, std::size_t e) {
    RayCastStats st;
    DirectionCache cache;
    const auto dense = [&](auto walk, auto inside) {
      for (std::size_t i = b; i < e; ++i)
        scores[i] = scoreView<Kernel, OccupancyGrid, decltype(walk)::value, decltype(inside)::value>(
            grid_, views[i], kernel, &st, &cache);
    };
    using Masks = std::integral_constant<Walk, Walk::Masks>;
    using Branches = std::integral_constant<Walk, Walk::Branches>;
    using Leap = std::bool_constant<SumsRuns<Kernel>::value>;
    if (sparse_mode_)
      for (std::size_t i = b; i < e; ++i) scores[i] = scoreView(sparse_grid_, views[i], kernel, &st, &cache);
    else if (grid_.cacheResident())
      leap ? dense(Masks{}, Leap{}) : dense(Masks{}, std::false_type{});
    else
      leap ? dense(Branches{}, Leap{}) : dense(Branches{}, std::false_type{});
    n_views_ += st.views, n_rays_ += st.rays_cast, n_steps_ += st.voxel_steps;
  });
}

namespace detail {
// Empty-space skipping along a ray from the camera o up to t0, where counting starts. A cell's
// clearance is the distance in cells from its centre to the nearest centre the field marks (an
// occupied cell; for the uniform field also one beside a cell of another probability): from any
// point in the cell a move of that less sqrt 3 (1.75, with a margin) reaches none. `camera_clear` is the
// camera cell's, less 1.75; `cells_per_t` is |dir| / resolution. Returns where the leaps stopped
// (at most t0), a step per leap.
template <class Grid>
double leap(const Grid& grid, const Eigen::Vector3d& o, const Eigen::Vector3d& dir, double cells_per_t, double t0,
            double camera_clear, std::uint64_t& steps) {
  const float* clear = grid.clearance().data();
  double t = std::min(camera_clear / cells_per_t, t0);
  ++steps;
  while (t < t0) {
    const double d = clear[grid.cellIndexAt(o + dir * t)] - 1.75;
    if (d < 2.0) break;
    t = std::min(t + d / cells_per_t, t0);
    ++steps;
  }
  return t;
}

/// `s` after adding `x` to it `n` times, each sum rounded as a double (to nearest, ties to even):
/// the value n additions in a row give, bit for bit, mostly without making them. Where s lies in
/// one binade and above x, every addition rounds the same fraction of x's last place away, so each
/// adds the same multiple of the binade's spacing until the sum nears the binade's top.
inline double addRepeated(double s, double x, std::uint64_t n) {
  constexpr double kTwo53 = 9007199254740992.0;
  const bool plain = !(x > 0.0) || !(s >= 0.0) || !std::isfinite(s) || !std::isfinite(x);
  while (n > 0) {
    if (plain || s < x || s < std::numeric_limits<double>::min()) {
      s += x, --n;
      continue;
    }
    int e;
    std::frexp(s, &e);
    const double u = std::ldexp(1.0, e - 53);                 // the spacing of doubles in [2^(e-1), 2^e)
    const double q = x / u, j = std::floor(q), frac = q - j;  // exact: u is a power of two
    if (frac == 0.5) {                                        // a tie: which way depends on the last bit of each sum
      s += x, --n;
      continue;
    }
    const std::uint64_t d = std::uint64_t(j) + (frac > 0.5 ? 1 : 0);  // what each addition adds, in u
    if (d == 0) return s;                                             // each rounds back to s
    // While m + k d + x/u < 2^53 (m = s/u), the k-th addition stays in the binade.
    const std::uint64_t used = std::uint64_t(s / u) + std::uint64_t(j);
    if (used >= std::uint64_t(kTwo53)) {  // the next sum leaves the binade
      s += x, --n;
      continue;
    }
    const std::uint64_t room = std::uint64_t(kTwo53) - used - 1;  // the k-th fits while k d <= room
    // Mostly all n fit: one multiplication, no division (n d < 2^64 while n < 2^11 or d < 2^53 / n).
    const std::uint64_t k = (n < (std::uint64_t(1) << 11) && (n - 1) * d <= room) ? n : std::min(n, room / d + 1);
    s += double(k * d) * u;  // exact: a multiple of u within the binade
    n -= k;
  }
  return s;
}
}  // namespace detail

template <class Kernel, class Grid, Walk kWalk, bool kLeapInside>
double ViewRayCaster::scoreView(const Grid& grid, const View& view, Kernel kernel, RayCastStats* stats,
                                DirectionCache* cache) const {
  const Pose T = view.T_world_camera();
  int c0, c1, r0, r1;
  if (stats) ++stats->views;
  if (!visibleRays(T, c0, c1, r0, r1)) return kernel.finishView(0.0);
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d o = T.translation();
  const float occ = occupied_;
  double total = 0.0;
  std::uint64_t rays = 0, steps = 0;
  constexpr bool kDense = std::is_same_v<Grid, OccupancyGrid>;
  constexpr Clearance kField = clearanceFor<Kernel>();
  constexpr bool kRuns = SumsRuns<Kernel>::value && kLeapInside;
  // Every ray's empty-space skipping (below) starts in the camera's cell: its clearance, once.
  // Only where the snapshot holds the field this kernel needs (setClearance()).
  bool skip = false;
  double camera_clear = 0.0;
  if constexpr (kDense && kField != Clearance::None) {
    skip = grid.clearanceKind() == kField;
    if (skip) camera_clear = grid.clearance()[grid.cellIndexAt(o)] - 1.75;
  }
  const double res = grid.resolution();
  // Every segment walked below runs from the camera or a point after it towards the target box
  // and ends in it: where both lie a cell or more inside the snapshot (prepare() makes them so),
  // so does every segment, and clipping it to the snapshot would change nothing.
  const Box3d within(grid.bounds().min() + Eigen::Vector3d::Constant(res),
                     grid.bounds().max() - Eigen::Vector3d::Constant(res));
  const Segment segment = within.contains(o) && within.contains(target_) ? Segment::Inside : Segment::Clip;
  if (cache) cache->bind(R, res, rays_.size());
  DirectionCache::Ray own;
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) {
      // The ray's z is 1 in the camera frame, so its parameter is the depth: [near, far] bounds it.
      const std::size_t k = std::size_t(r) * cols_ + c;
      const DirectionCache::Ray& ray = cache ? cache->get(k, rays_[k]) : (own = DirectionCache::make(R, rays_[k], res));
      const Eigen::Vector3d& dir = ray.d.dir;
      double t0, t1;
      if (!clipRayToBox(target_, o, dir, ray.d.inv, near_m_, far_m_, t0, t1)) continue;
      ++rays;
      kernel.beginRay();
      bool stopped = false;
      double t_start = 0.0;
      if constexpr (kDense && (kField == Clearance::Occupied || kField == Clearance::OccupiedAndUniform)) {
        if (skip) {
          // Empty-space skipping up to where counting starts (t0); near an occupied cell the exact
          // traversal takes over.
          bool blocked = false;
          const double t = camera_clear >= 2.0 && t0 > 0.0
                               ? detail::leap(grid, o, dir, ray.cells_per_t, t0, camera_clear, steps)
                               : 0.0;
          if (t < t0) {
            // The cell where counting starts belongs to the counting pass below, also when it
            // began before t0 (near_m inside the box): it is counted there, then may stop the ray.
            const std::size_t first_counted = grid.cellIndexAt(detail::segmentStart(o, dir, t0, t1));
            grid.template traverse<kWalk>(
                o, ray.d, t, t0,
                [&](std::size_t idx, float p, double, double) {
                  if (idx == first_counted) return false;
                  ++steps;
                  if (p > occ) blocked = true;
                  return !blocked;
                },
                segment);
          }
          if (blocked) {
            total += kernel.endRay(true);
            continue;
          }
          t_start = t0;
        }
      }
      if constexpr (kDense && kRuns) {
        // On a segment of a few cells a leap saves little, and looking for one costs the walk.
        if (skip && segment == Segment::Inside && (t1 - t0) * ray.cells_per_t >= kRunSegmentCells) {
          total = walkRuns<kWalk>(grid, o, ray, t_start, t0, t1, kernel, total, stopped, steps);
          total += kernel.endRay(stopped);
          continue;
        }
      }
      // Every cell from t_start on, counted once the ray is in the box and in range.
      const auto walk = [&](std::size_t idx, float p, double, double t_exit) {
        ++steps;
        total += kernel.cell(idx, p, t_exit > t0 + 1e-9);
        if (p > occ) {
          stopped = true;
          return false;
        }
        return true;
      };
      if constexpr (!kDense && CountedOnly<Kernel>::value) {
        // The sparse snapshot has no field: what it leaps over is its blocks of one value (an
        // absent block's 0.5, free space seen as often throughout), up to the threshold. As on the
        // dense one, the leaps in front of the target stop before the cell where counting starts.
        const double tpc = 1.0 / ray.cells_per_t;
        int first_counted[3];
        grid.cellAt(detail::segmentStart(o, dir, t0, t1), first_counted);
        bool blocked = false;
        grid.traverseRuns(
            o, ray.d, 0.0, t0, t0 - 2.0 * tpc, occ,
            [&](std::size_t, float p, double, double, int cx, int cy, int cz) {
              if (cx == first_counted[0] && cy == first_counted[1] && cz == first_counted[2]) return false;
              ++steps;
              if (p > occ) blocked = true;
              return !blocked;
            },
            [&](std::uint64_t, float) { return ++steps, true; }, segment);
        if (blocked) {
          total += kernel.endRay(true);
          continue;
        }
        t_start = t0;
        if constexpr (SumsRuns<Kernel>::value) {
          // Inside the target n cells of one probability add its value n times.
          grid.traverseRuns(
              o, ray.d, t0, t1, t1 - 2.0 * tpc, occ, walk,
              [&](std::uint64_t n, float p) {
                ++steps;
                total = detail::addRepeated(total, kernel.cell(kNoCell, p, true), n);
                return true;
              },
              segment);
          total += kernel.endRay(stopped);
          continue;
        }
      }
      if constexpr (kDense && kField == Clearance::Uniform) {
        if (skip && camera_clear >= 2.0 && t0 > 0.0) {
          // Leaps as above, through cells of the camera cell's probability (none above the
          // threshold), up to t0: the kernel counts nothing there, it only scales.
          const double t = detail::leap(grid, o, dir, ray.cells_per_t, t0, camera_clear, steps);
          // The walk steps one axis at a time, so from the cell it starts in to the one it resumes
          // in (both found as traverse() finds a start cell) it crosses their axis distance in cells.
          int a[3], b[3];
          grid.cellAt(detail::segmentStart(o, dir, 0.0, t1), a);
          grid.cellAt(detail::segmentStart(o, dir, t, t1), b);
          const int n = detail::axisDistance(a, b);
          if (n > 0) kernel.pass(grid.at(a[0], a[1], a[2]), n);
          t_start = t;
        }
      }
      grid.template traverse<kWalk>(o, ray.d, t_start, t1, walk, segment);
      total += kernel.endRay(stopped);
    }
  if (stats) stats->rays_cast += rays, stats->voxel_steps += steps;
  return kernel.finishView(total);
}

template <Walk kWalk, class Kernel>
[[gnu::noinline]] double ViewRayCaster::walkRuns(const OccupancyGrid& grid, const Eigen::Vector3d& o,
                                                 const DirectionCache::Ray& ray, double t, double t0, double t1,
                                                 Kernel& kernel, double total, bool& stopped_out,
                                                 std::uint64_t& steps_out) const {
  // Kept here, not behind the references: the kernel's stores could alias them, and each step
  // would store and load them again.
  std::uint64_t steps = 0;
  bool stopped = false;
  const Eigen::Vector3d& dir = ray.d.dir;
  const double cpt = ray.cells_per_t;
  const float occ = occupied_;
  // Leaps end two cells before the segment does, so that the walk takes its last cells by its own
  // end rule.
  const double tpc = 1.0 / cpt;  // t per cell: the leaps multiply (an ulp of their length is within the margin)
  const double t_last = t1 - 2.0 * tpc;
  for (;;) {
    double t_from = -1.0, d = 0.0;
    std::size_t from = 0;
    int a[3] = {0, 0, 0};
    // The field is read every fourth step: every step, with a branch that goes either way, cost
    // the walk a fifth or more where it found few leaps.
    unsigned phase = 0;
    grid.template traverse<kWalk>(
        o, ray.d, t, t1,
        [&](std::size_t idx, float p, double t_enter, double t_exit, int cx, int cy, int cz) {
          ++steps;
          const bool counted = t_exit > t0 + 1e-9;  // as in scoreView's walk
          // A leap from a cell wholly past t0 (so that all it crosses is counted).
          if ((++phase & 3u) == 0 && t_enter > t0 + 1e-9) {
            const int c[3] = {cx, cy, cz};
            d = grid.uniformClearanceAt(c) - 1.75;
            if (d >= kRunLeapCells && std::min(t_enter + d * tpc, t_last) > t_enter + kRunLeapCells * tpc) {
              t_from = t_enter, from = idx, a[0] = cx, a[1] = cy, a[2] = cz;
              return false;
            }
          }
          total += kernel.cell(idx, p, counted);
          if (p > occ) {
            stopped = true;
            return false;
          }
          return true;
        },
        Segment::Inside);
    if (t_from < 0.0) {
      steps_out += steps, stopped_out = stopped;
      return total;
    }
    // Leaps while the field allows, sampled where the leaps land (detail::leap's rule).
    t = std::min(t_from + d * tpc, t_last);
    ++steps;
    for (int c[3]; t < t_last; ++steps) {
      grid.cellAt(o + dir * t, c);
      const double more = grid.uniformClearanceAt(c) - 1.75;
      if (more < 2.0) break;
      t = std::min(t + more * tpc, t_last);
    }
    // Counted cells of one probability from the cell the leap left to the one it lands in, found
    // as traverse() finds a start cell: the walk steps one axis at a time, so it would have
    // crossed their axis distance.
    int b[3];
    grid.cellAt(detail::segmentStart(o, dir, t, t1), b);
    const int n = detail::axisDistance(a, b);
    total = detail::addRepeated(total, kernel.cell(from, grid.at(a[0], a[1], a[2]), true), std::uint64_t(n));
  }
}

}  // namespace vantage

#include "vantage/detail/view_ray_caster_reference.hpp"
