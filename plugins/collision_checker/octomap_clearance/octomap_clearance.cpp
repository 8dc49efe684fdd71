// A point is free when it lies in the workspace and no obstacle cell (occupied, and optionally
// unknown) is within the clearance. Queries are O(1): per map revision the checker computes a
// Euclidean distance transform of the obstacle cells over the workspace (Felzenszwalb &
// Huttenlocher's separable lower-envelope algorithm), so hill climbing and the 65,856-view grid
// cost one lookup per view.
#include <octomap/OcTree.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <vector>

#include "vantage/context.hpp"
#include "vantage/distance_transform.hpp"
#include "vantage/roles/collision_checker.hpp"
#include "vantage/world_model.hpp"

namespace vantage::collision_checker {

class OctomapClearance : public CollisionChecker {
 public:
  static void declareParameters(ParamBinder<OctomapClearance>& p) {
    p.add("clearance_m", &OctomapClearance::clearance_param_,
          "minimum distance to any obstacle cell's centre; < 0: uav.radius_m")
        .withUnit("m");
    p.add("unknown_is_occupied", &OctomapClearance::unknown_blocks_,
          "treat never-observed cells as obstacles (conservative)");
    p.add("occupied_threshold", &OctomapClearance::threshold_, "cells with P above this are obstacles").range(0.5, 1.0);
    p.add("segment_step_m", &OctomapClearance::step_param_, "sampling of path segments; 0 = half the map resolution")
        .atLeast(0)
        .withUnit("m");
  }
  void configure(const PlanningContext& ctx) override {
    ctx_ = &ctx;
    dist2_.clear();
    built_.store(0);
    clearance_ = clearance_param_ < 0 ? ctx.uav().radius_m : clearance_param_;
    step_ = step_param_ > 0 ? step_param_ : 0.5 * ctx.map().resolution();
    // The distance field covers the workspace (and the clearance around it) at the map's cells.
    const Eigen::Vector3d extent =
        ctx.workspace().sizes() + Eigen::Vector3d::Constant(2 * (clearance_ + ctx.map().resolution()));
    const double cells = (extent / ctx.map().resolution()).prod();
    checkBudget(cells * sizeof(float) / (1 << 20), ctx.budget().memory_mb,
                "octomap_clearance's distance field over the workspace", "MiB", "memory_mb",
                "shrink the workspace or coarsen map.resolution_m");
  }

  bool isFree(const Eigen::Vector3d& p) const override {
    if (!ctx_->workspace().contains(p)) return false;
    refresh();
    int c[3];
    for (int a = 0; a < 3; ++a) {
      c[a] = int(std::floor((p[a] - origin_[a]) / res_));
      if (c[a] < 0 || c[a] >= n_[a]) return false;
    }
    return beyondClearance(dist2_[(std::size_t(c[2]) * n_[1] + c[1]) * n_[0] + c[0]]);
  }

  bool isSegmentFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const override {
    const double len = (b - a).norm();
    const int steps = std::max(1, int(std::ceil(len / step_)));
    for (int i = 0; i <= steps; ++i)
      if (!isFree(a + (b - a) * (double(i) / steps))) return false;
    return true;
  }

 private:
  // Rebuilds the distance field when the map changed (once, under the lock; queries from other
  // threads wait). Squared distances in cells, between cell centres; the grid spans the
  // workspace plus the clearance so walls outside still count.
  void refresh() const {
    const WorldModel& map = ctx_->map();
    if (built_.load(std::memory_order_acquire) == map.revision() + 1) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (built_.load(std::memory_order_relaxed) == map.revision() + 1) return;
    rebuild(map);
    built_.store(map.revision() + 1, std::memory_order_release);
  }
  void rebuild(const WorldModel& map) const {
    res_ = map.resolution();
    Box3d region = ctx_->workspace();
    region.extend(region.min() - Eigen::Vector3d::Constant(clearance_ + res_));
    region.extend(region.max() + Eigen::Vector3d::Constant(clearance_ + res_));
    long lo[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = long(std::floor(region.min()[a] / res_));
      n_[a] = int(std::ceil(region.max()[a] / res_) - lo[a]);
      origin_[a] = lo[a] * res_;
    }
    // isFree asks only whether the nearest obstacle is beyond the clearance: squared distances
    // from the first free one (`cap`, the least integer isFree calls free) on read as the cap.
    float cap = std::floor(float(clearance_ * clearance_ / (res_ * res_)));
    while (cap > 0 && beyondClearance(cap - 1)) cap -= 1;
    while (!beyondClearance(cap)) cap += 1;
    const float empty = std::min(cap, kNoObstacle);
    const std::size_t total = std::size_t(n_[0]) * n_[1] * n_[2];
    const bool fresh = dist2_.size() != total;
    if (unknown_blocks_ || fresh) dist2_.assign(total, unknown_blocks_ ? 0.0f : empty);
    // The leaves over the field: each obstacle leaf's cells (or, when unknown cells block, each
    // known free leaf's) to fn(cell index, obstacle).
    const auto forEachLeafCell = [&](auto&& fn) {
      const octomap::OcTree& tree = map.octree();
      if (tree.size() == 0) return;
      const long offset = long(tree.coordToKey(0.0));
      auto key = [&](long i) { return octomap::key_type(i + offset); };
      const octomap::OcTreeKey kmin(key(lo[0]), key(lo[1]), key(lo[2]));
      const octomap::OcTreeKey kmax(key(lo[0] + n_[0] - 1), key(lo[1] + n_[1] - 1), key(lo[2] + n_[2] - 1));
      for (auto it = tree.begin_leafs_bbx(kmin, kmax), end = tree.end_leafs_bbx(); it != end; ++it) {
        const bool obstacle = it->getOccupancy() > threshold_;
        if (!obstacle && !unknown_blocks_) continue;
        const octomap::OcTreeKey k = it.getIndexKey();
        const long span = 1L << (tree.getTreeDepth() - it.getDepth());
        long c0[3], c1[3];
        for (int a = 0; a < 3; ++a) {
          c0[a] = std::max(0L, long(k[a]) - offset - lo[a]);
          c1[a] = std::min(long(n_[a]), long(k[a]) - offset - lo[a] + span);
        }
        for (long z = c0[2]; z < c1[2]; ++z)
          for (long y = c0[1]; y < c1[1]; ++y)
            for (long x = c0[0]; x < c1[0]; ++x) fn((std::size_t(z) * n_[1] + y) * n_[0] + x, obstacle);
      }
    };
    if (unknown_blocks_) {  // nearly every cell an obstacle at first: the whole field each time
      forEachLeafCell([&](std::size_t i, bool obstacle) { dist2_[i] = obstacle ? 0.0f : empty; });
      rows_.assign(std::size_t(n_[1]) * n_[2], 1);
      squaredDistanceTransform(dist2_, n_[0], n_[1], n_[2], ctx_->threads(), cap, rows_);
      return;
    }
    std::vector<std::uint64_t>& now = next_obstacles_;
    now.assign((total + 63) / 64, 0);
    forEachLeafCell([&](std::size_t i, bool) { now[i >> 6] |= std::uint64_t(1) << (i & 63); });
    bool removed = false;
    int added_lo[3] = {n_[0], n_[1], n_[2]}, added_hi[3] = {-1, -1, -1};  // the new obstacles' cells
    for (std::size_t w = 0; w < now.size() && !fresh; ++w) {
      removed = removed || (obstacles_[w] & ~now[w]);
      for (std::uint64_t b = now[w] & ~obstacles_[w]; b; b &= b - 1) {
        std::size_t i = w * 64 + std::size_t(__builtin_ctzll(b));
        for (int a = 0; a < 3; ++a) {
          const int c = int(i % std::size_t(n_[a]));
          added_lo[a] = std::min(added_lo[a], c);
          added_hi[a] = std::max(added_hi[a], c);
          i /= std::size_t(n_[a]);
        }
      }
    }
    obstacles_.swap(now);
    if (!fresh && !removed) {
      if (added_hi[0] < 0) return;  // the same obstacles: the same field
      // New obstacles only lower distances: each cell's is the least of the old field's and that
      // of the obstacles in a box around the new ones, which reaches no farther than the cap.
      int reach = 0;
      while (double(reach + 1) * (reach + 1) < double(cap)) ++reach;
      int b0[3], m[3];
      std::size_t sub_cells = 1;
      for (int a = 0; a < 3; ++a) {
        b0[a] = std::max(0, added_lo[a] - reach);
        m[a] = std::min(n_[a] - 1, added_hi[a] + reach) - b0[a] + 1;
        sub_cells *= std::size_t(m[a]);
      }
      // Far apart, the new cells' box is most of the field: then a new field costs no more.
      if (sub_cells < total / 2) {
        std::vector<float> sub(sub_cells, empty);
        const auto at = [&](const int* c) {
          return (std::size_t(c[2] + b0[2]) * n_[1] + std::size_t(c[1] + b0[1])) * n_[0] + std::size_t(c[0] + b0[0]);
        };
        int c[3];
        for (c[2] = 0; c[2] < m[2]; ++c[2])
          for (c[1] = 0; c[1] < m[1]; ++c[1])
            for (c[0] = 0; c[0] < m[0]; ++c[0])
              if (const std::size_t i = at(c); (obstacles_[i >> 6] >> (i & 63)) & 1)
                sub[(std::size_t(c[2]) * m[1] + c[1]) * m[0] + c[0]] = 0.0f;
        squaredDistanceTransform(sub, m[0], m[1], m[2], ctx_->threads(), cap);
        for (c[2] = 0; c[2] < m[2]; ++c[2])
          for (c[1] = 0; c[1] < m[1]; ++c[1]) {
            bool near = false;
            for (c[0] = 0; c[0] < m[0]; ++c[0]) {
              float& d = dist2_[at(c)];
              d = std::min(d, sub[(std::size_t(c[2]) * m[1] + c[1]) * m[0] + c[0]]);
              near = near || d != empty;
            }
            if (near) rows_[std::size_t(c[2] + b0[2]) * n_[1] + std::size_t(c[1] + b0[1])] = 1;
          }
        return;
      }
    }
    // A new field: only the last one's cells below the cap differ from an empty field, so
    // setting them back costs what the obstacles' surroundings cost, where a fill of the whole
    // field (and the transform reading it) was most of a rebuild.
    const std::size_t rows = std::size_t(n_[1]) * n_[2];
    if (!fresh)
      for (std::size_t r = 0; r < rows; ++r)
        if (rows_[r]) std::fill_n(dist2_.begin() + std::ptrdiff_t(r * std::size_t(n_[0])), n_[0], empty);
    rows_.assign(rows, 0);
    for (std::size_t w = 0; w < obstacles_.size(); ++w)
      for (std::uint64_t b = obstacles_[w]; b; b &= b - 1) {
        const std::size_t i = w * 64 + std::size_t(__builtin_ctzll(b));
        dist2_[i] = 0.0f;
        rows_[i / std::size_t(n_[0])] = 1;
      }
    squaredDistanceTransform(dist2_, n_[0], n_[1], n_[2], ctx_->threads(), cap, rows_);
  }

  // The obstacle nearest a cell is farther than the clearance (d2: its squared distance in cells).
  bool beyondClearance(float d2) const { return double(d2) * res_ * res_ > clearance_ * clearance_; }

  const PlanningContext* ctx_ = nullptr;
  double clearance_param_ = -1.0, step_param_ = 0.0;
  double clearance_ = 0.2, threshold_ = 0.5, step_ = 0.0125;
  bool unknown_blocks_ = false;
  // The distance field, derived from the map at revision built_ - 1 (0: none yet).
  mutable std::mutex mutex_;
  mutable std::atomic<std::uint64_t> built_{0};
  mutable double res_ = 0.025;
  mutable Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  mutable int n_[3] = {0, 0, 0};
  mutable std::vector<float> dist2_;
  mutable std::vector<std::uint64_t> obstacles_;  // the obstacle cells dist2_ was built from, a bit each
  mutable std::vector<std::uint64_t> next_obstacles_;
  mutable std::vector<char> rows_;  // dist2_'s rows (along x, [y + z n_[1]]) that hold a cell below the cap
};

}  // namespace vantage::collision_checker

VANTAGE_EXPORT_COLLISION_CHECKER(octomap_clearance, vantage::collision_checker::OctomapClearance,
                                 "clearance from occupied (optionally unknown) map cells inside the workspace")
