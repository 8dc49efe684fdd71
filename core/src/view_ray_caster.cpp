#include "vantage/view_ray_caster.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "vantage/context.hpp"
#include "vantage/errors.hpp"
#include "vantage/world_model.hpp"

namespace vantage {

void ViewRayCaster::configure(const CameraModel& camera, int ray_step_px, double occupied_threshold,
                              const Box3d& target_box, Engine engine) {
  camera_ = camera;
  if (ray_step_px > 0) camera_.ray_step_px = ray_step_px;
  const std::string bad = camera_.validate();
  if (!bad.empty()) throw ConfigError("ray caster: " + bad);
  rays_ = camera_.subsampledRays();
  cols_ = camera_.raysPerRow();
  rows_ = camera_.raysPerColumn();
  step_ = camera_.ray_step_px;
  near_m_ = camera_.near_m;
  far_m_ = camera_.far_m;
  occupied_ = static_cast<float>(occupied_threshold);
  raw_target_ = target_box;
  target_ = target_box;
  snapped_res_ = 0.0;
  engine_ = engine;
  have_grid_ = false;
  resetStats();
}

void ViewRayCaster::snapTarget(double res) {
  if (snapped_res_ == res) return;
  // The cells whose centres lie in the target box (as WorldModel::countCells counts them): both
  // engines then agree on which cells are "inside", whether or not the box is cell-aligned.
  Eigen::Vector3d lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::ceil(raw_target_.min()[a] / res - 0.5) * res;
    hi[a] = (std::floor(raw_target_.max()[a] / res - 0.5) + 1.0) * res;
  }
  target_ = Box3d(lo, hi);
  snapped_res_ = res;
}

void ViewRayCaster::DirectionCache::bind(const Eigen::Matrix3d& R, double res, std::size_t rays) {
  if (stamp_.size() != rays) {
    rays_.resize(rays);
    stamp_.assign(rays, 0);
    generation_ = 0;
  } else if (generation_ != 0 && R == R_ && res == res_) {
    // Equal values give equal rays: a zero's sign in R can only flip a zero of the direction,
    // which every use tests as zero before it divides.
    return;
  }
  R_ = R;
  res_ = res;
  if (++generation_ == 0) {  // wrapped: stamps of 2^32 orientations ago would look current
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    generation_ = 1;
  }
}

bool ViewRayCaster::visibleRays(const Pose& T, int& c0, int& c1, int& r0, int& r1) const {
  // A ray counts the target box only at depths in [near, far] (its parameter is the depth), so
  // the rays that can see it pass through the projection of the box clipped to that slab: a
  // convex polytope whose vertices are the box's corners inside the slab and the points where its
  // edges cross the slab's two planes. (Projecting the 8 corners alone had no finite rectangle
  // once a corner lay behind the camera: such views tested all of the image's rays, and in
  // bench eval's exhaustive sweep a fifth of the views did, three of every four rays tested.)
  const Eigen::Matrix3d Rt = T.linear().transpose();
  const Eigen::Vector3d o = T.translation();
  Eigen::Vector3d pc[8];
  for (int i = 0; i < 8; ++i)
    pc[i] = Rt * (Eigen::Vector3d((i & 1) ? target_.max().x() : target_.min().x(),
                                  (i & 2) ? target_.max().y() : target_.min().y(),
                                  (i & 4) ? target_.max().z() : target_.min().z()) -
                  o);
  double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
  const auto add = [&](const Eigen::Vector3d& p) {
    const double u = camera_.fx * p.x() / p.z() + camera_.cx, v = camera_.fy * p.y() / p.z() + camera_.cy;
    umin = std::min(umin, u), umax = std::max(umax, u), vmin = std::min(vmin, v), vmax = std::max(vmax, v);
  };
  for (int i = 0; i < 8; ++i)
    if (pc[i].z() >= near_m_ && pc[i].z() <= far_m_) add(pc[i]);
  for (int i = 0; i < 8; ++i)
    for (const int bit : {1, 2, 4}) {
      if (i & bit) continue;
      const Eigen::Vector3d &a = pc[i], &b = pc[i | bit];
      for (const double z : {near_m_, far_m_})
        if ((a.z() - z) * (b.z() - z) < 0.0) {
          Eigen::Vector3d x = a + (z - a.z()) / (b.z() - a.z()) * (b - a);
          x.z() = z;
          add(x);
        }
    }
  if (umin > umax) return false;  // nothing of the box at a depth the rays count
  // Ray (c, r) passes through pixel ((c + 0.5) step, (r + 0.5) step). The rectangle grows by
  // 1e-6 px against the rounding of the vertices above: a ray grazing the polytope is kept.
  // Clamped as doubles: a vertex just past the near plane can project far outside any int.
  constexpr double kSlack_px = 1e-6;
  const auto first = [&](double x, int n) {
    return int(std::clamp(std::ceil((x - kSlack_px) / step_ - 0.5), 0.0, double(n)));
  };
  const auto last = [&](double x, int n) {
    return int(std::clamp(std::floor((x + kSlack_px) / step_ - 0.5), -1.0, double(n - 1)));
  };
  c0 = first(umin, cols_), c1 = last(umax, cols_);
  r0 = first(vmin, rows_), r1 = last(vmax, rows_);
  return c0 <= c1 && r0 <= r1;
}

namespace {
// The snapshot covers what the views can reach, grown so that small moves reuse it.
constexpr double kSnapshotMargin_m = 0.5;
}  // namespace

void ViewRayCaster::prepare(const WorldModel& map, const std::vector<View>& views, int threads) {
  snapTarget(map.resolution());
  Box3d need = target_;
  for (const auto& v : views) need.extend(v.position_m);
  const Box3d held = sparse_mode_ ? sparse_grid_.bounds() : grid_.bounds();
  const std::uint64_t revision = sparse_mode_ ? sparse_grid_.revision() : grid_.revision();
  if (have_grid_ && revision == map.revision() && held.contains(need)) {
    if (!sparse_mode_ && grid_.clearanceKind() != clearance_) computeField(threads);
    return;
  }
  // A margin so that small moves (hill climbing) reuse the snapshot.
  Box3d region = need;
  region.extend(need.min() - Eigen::Vector3d::Constant(kSnapshotMargin_m));
  region.extend(need.max() + Eigen::Vector3d::Constant(kSnapshotMargin_m));
  const double res = map.resolution();
  const Eigen::Vector3d extent = region.sizes() + Eigen::Vector3d::Constant(2 * res);
  // A float of occupancy and one of clearance per cell (none without a field), and one of
  // uniform clearance per cell of the target.
  const double fields = clearance_ == Clearance::None ? 0.0 : 1.0;
  const double target_cells =
      clearance_ == Clearance::OccupiedAndUniform ? (target_.sizes() / res + Eigen::Vector3d::Constant(3)).prod() : 0.0;
  const double dense_mib = ((extent / res).prod() * (1.0 + fields) + target_cells) * sizeof(float) / (1 << 20);
  have_grid_ = false;  // until the new one is built and within the budget
  sparse_mode_ = dense_mib > std::min(dense_limit_mib_, memory_budget_mb_);
  if (sparse_mode_) {
    grid_ = OccupancyGrid();  // give its memory back before the sparse one is built
    // Its bit per block of the box is the one part that grows with the box: a box whose bits
    // alone pass the budget (views kilometres out) is refused before they are allocated.
    const auto budget = [&](double mib) {
      checkBudget(mib, memory_budget_mb_,
                  "the scorer's sparse map snapshot (what the map knows around the target and the views)", "MiB",
                  "memory_mb", "move the views nearer the target, shrink the target, or coarsen map.resolution_m");
    };
    const Eigen::Array3d blocks = (extent / (res * SparseOccupancyGrid::kBlock)).array().ceil();
    budget(blocks.prod() / 8.0 / (1 << 20));
    // A thin box passes the bits' budget but not the keys' 21 bits an axis.
    if (blocks.maxCoeff() + 1 > double(SparseOccupancyGrid::kMaxBlocksPerAxis))
      throw ConfigError(
          "the scorer's sparse map snapshot (what the map knows around the target and the views) "
          "would span " +
          std::to_string(static_cast<long long>(blocks.maxCoeff() * res * SparseOccupancyGrid::kBlock / 1000)) +
          " km along one axis, more than its block keys address (" +
          std::to_string(SparseOccupancyGrid::kMaxBlocksPerAxis) + " blocks of " +
          std::to_string(SparseOccupancyGrid::kBlock) +
          " cells); move the views nearer the target, or coarsen map.resolution_m");
    sparse_grid_ = SparseOccupancyGrid(map, region);
    // Once per rebuild (per map update), so that a user sees which snapshot scores.
    spdlog::debug("scorer snapshot: sparse, {} blocks, {:.1f} MiB (dense would take {:.0f} MiB, over {:.0f})",
                  sparse_grid_.blocks(), sparse_grid_.memoryMiB(), dense_mib,
                  std::min(dense_limit_mib_, memory_budget_mb_));
    budget(sparse_grid_.memoryMiB());
  } else {
    sparse_grid_ = SparseOccupancyGrid();
    grid_ = OccupancyGrid(map, region);
    computeField(threads);
  }
  have_grid_ = true;
  ++generation_;
}

void ViewRayCaster::computeField(int threads) {
  // Empty-space skipping before the target (scoreView), with the field the kernel reads.
  switch (clearance_) {
    case Clearance::Occupied:
      grid_.computeClearance(occupied_, threads);
      break;
    case Clearance::Uniform:
      grid_.computeUniformClearance(occupied_, threads);
      break;
    case Clearance::OccupiedAndUniform:
      grid_.computeClearances(occupied_, target_, threads);
      break;
    case Clearance::None:
      grid_.dropClearance();
      break;
  }
}

const OccupancyGrid& ViewRayCaster::snapshot(const WorldModel& map, const std::vector<View>& views, int threads) {
  prepare(map, views, threads);
  if (sparse_mode_)
    throw ConfigError("this scorer keeps data per cell of a dense map snapshot, which here would pass " +
                      std::to_string(int(std::min(dense_limit_mib_, memory_budget_mb_))) +
                      " MiB; choose a scorer without per-cell side data (gaussian, entropy, the visibility gains), "
                      "move the views nearer the target, or coarsen map.resolution_m");
  return grid_;
}

}  // namespace vantage
