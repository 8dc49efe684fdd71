#pragma once
// The map over a box in blocks of 8 x 8 x 8 cells, only where the map knows something: a block
// with no observed cell is absent and reads 0.5 (unknown); a block whose cells all hold one value
// keeps that value alone (free space seen as often throughout). ViewRayCaster uses it instead of the
// dense OccupancyGrid where that would exceed its limit (a site-sized scene at a fine
// resolution): memory then grows with what was observed, not with the volume the views span.
// Same cells, origin and traversal arithmetic as OccupancyGrid, so the same scores.
#include <algorithm>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "vantage/occupancy_grid.hpp"

namespace vantage {

class SparseOccupancyGrid {
 public:
  static constexpr int kBlockBits = 3;  // 8^3 cells a block: 2 KiB, a few cache lines a ray crosses
  static constexpr int kBlock = 1 << kBlockBits;
  /// Blocks a side its block keys address (21 bits an axis): the most a box may span along any
  /// axis (at 5 cm cells, 839 km). The constructor throws std::length_error past it.
  static constexpr long kMaxBlocksPerAxis = 1L << 21;

  SparseOccupancyGrid() = default;
  /// The cells of `map` over `region`, aligned as OccupancyGrid(map, region) aligns them.
  SparseOccupancyGrid(const WorldModel& map, const Box3d& region);

  const Eigen::Vector3d& origin() const { return origin_; }
  double resolution() const { return res_; }
  int nx() const { return n_[0]; }
  int ny() const { return n_[1]; }
  int nz() const { return n_[2]; }
  Box3d bounds() const { return Box3d(origin_, origin_ + res_ * Eigen::Vector3d(n_[0], n_[1], n_[2])); }
  std::uint64_t revision() const { return revision_; }
  /// Blocks in which the map knows something (the ones of one value among them).
  std::size_t blocks() const { return blocks_; }
  /// Of those, the ones whose cells all hold one value (no cell values kept).
  std::size_t uniformBlocks() const { return blocks_ - p_.size() / kBlockCells; }
  /// Cell values, the block table and a bit per block of the box.
  double memoryMiB() const {
    return double(p_.size() * sizeof(float) + slots_.size() * sizeof(Slot) + known_.size() * 8) / (1 << 20);
  }
  /// Occupancy of cell (ix, iy, iz) of the box; 0.5 where nothing was observed.
  float at(int ix, int iy, int iz) const;

  /// The cell containing `p`, clamped into the box, as coordinates (OccupancyGrid::cellAt).
  void cellAt(const Eigen::Vector3d& p, int c[3]) const { detail::cellOf(origin_, res_, inv_res_, n_, p, c); }

  /// As OccupancyGrid::traverse (with the cell's coordinates too where the kernel takes them),
  /// except that a cell has no linear index: the kernel gets kNoCell.
  template <class Kernel>
  void traverse(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_begin, double t_end,
                Kernel&& kernel) const {
    traverse(origin, RayDirection(dir, res_), t_begin, t_end, kernel);
  }
  /// Always walks with masks: its blocks are what the map knows, a few MiB (kWalk is for callers
  /// generic over both snapshots).
  template <Walk kWalk = Walk::BySize, class Kernel>
  void traverse(const Eigen::Vector3d& origin, const RayDirection& ray, double t_begin, double t_end, Kernel&& kernel,
                Segment segment = Segment::Clip) const {
    traverseRuns(
        origin, ray, t_begin, t_end, -std::numeric_limits<double>::infinity(), 0.0f, kernel,
        [](std::uint64_t, float) { return true; }, segment);
  }
  /// As traverse(), except where the walk steps, after t_begin (into a block, or past the first
  /// cell), into a block of one value p <= `most` (an absent block's 0.5, or a block the map holds
  /// at one value throughout): there it calls `run(n, p)` once for the n cells of p it would cross
  /// in that block and the blocks of p straight after it, up to `t_last` at most, in place of
  /// `kernel` per cell, and walks on from the cell after them; false from `run` stops the ray.
  /// n is the walk's count: it steps one axis at a time, so from the cell it left to the one it
  /// resumes in it crosses their axis distance.
  template <class Kernel, class Run>
  void traverseRuns(const Eigen::Vector3d& origin, const RayDirection& ray, double t_begin, double t_end, double t_last,
                    float most, Kernel&& kernel, Run&& run, Segment segment = Segment::Clip) const;
  /// A run is taken only where it crosses this many cells' worth of the ray, at least: the walk
  /// starts again after it, which costs about as much as a few steps.
  static constexpr double kRunCells = 4.0;

 private:
  static std::uint64_t blockKey(int bx, int by, int bz) {  // each in [0, kMaxBlocksPerAxis)
    return (std::uint64_t(std::uint32_t(bx)) << 42) | (std::uint64_t(std::uint32_t(by)) << 21) | std::uint32_t(bz);
  }
  static constexpr std::size_t kBlockCells = std::size_t(kBlock) * kBlock * kBlock;
  static constexpr std::uint32_t kOneValue = ~std::uint32_t(0);
  /// A block's cell values, or none where all its cells hold `value` (absent blocks: 0.5).
  struct BlockRef {
    const float* p;
    float value;  // NaN where the block has cell values
  };
  /// An open-addressing table, not a std::unordered_map: a ray looks a block up every few cells,
  /// and the map's division by a prime and its chain of nodes cost the walk (bench scale's 10 m
  /// target, 3.9 -> 3.8 ms a view; measured with the walk of 1dce075).
  BlockRef block(int bx, int by, int bz) const {
    if (!known(bx, by, bz)) return {nullptr, 0.5f};
    const std::uint64_t key = blockKey(bx, by, bz);
    for (std::size_t i = slotOf(key);; i = (i + 1) & mask_) {
      const Slot& s = slots_[i];
      if (s.key == key)
        return {s.index == kOneValue ? nullptr : p_.data() + std::size_t(s.index) * kBlockCells, s.value};
      if (s.key == kEmptyKey) return {nullptr, 0.5f};
    }
  }
  /// Whether the map knows something in the block: a bit per block of the box, read before the
  /// table (most blocks a ray crosses in a site are absent, and the table's probe was the leaps'
  /// largest cost).
  bool known(int bx, int by, int bz) const {
    const std::size_t i = (std::size_t(bz) * nb_[1] + std::size_t(by)) * nb_[0] + std::size_t(bx);
    return (known_[i >> 6] >> (i & 63)) & 1u;
  }
  // Fibonacci hashing: the key's high product bits, the table's size a power of two.
  std::size_t slotOf(std::uint64_t key) const { return std::size_t((key * 0x9E3779B97F4A7C15ull) >> shift_); }
  static int inBlock(int x, int y, int z) {
    return (((z & (kBlock - 1)) << kBlockBits | (y & (kBlock - 1))) << kBlockBits) | (x & (kBlock - 1));
  }

  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double res_ = 1.0, inv_res_ = 1.0;
  int n_[3] = {0, 0, 0};
  struct Slot {
    std::uint64_t key;    // kEmptyKey where free: no block's key (its bit 63 is clear)
    std::uint32_t index;  // the block's values in p_ (from index * kBlockCells), or kOneValue
    float value;          // that one value, NaN where it has cell values
  };
  static constexpr std::uint64_t kEmptyKey = ~std::uint64_t(0);
  std::vector<Slot> slots_ = std::vector<Slot>(2, Slot{kEmptyKey, 0, 0.0f});  // at most half full
  std::size_t blocks_ = 0;
  int nb_[3] = {0, 0, 0};  // blocks a side, the last ones partly outside the box
  std::vector<std::uint64_t> known_ = std::vector<std::uint64_t>(1, 0);  // a bit per block, x fastest
  std::size_t mask_ = 1;
  int shift_ = 63;
  std::vector<float> p_;
  std::uint64_t revision_ = 0;
};

// Inlined into its caller, as OccupancyGrid::traverse is (detail::walkCells says why).
template <class Kernel, class Run>
[[gnu::always_inline]] inline void SparseOccupancyGrid::traverseRuns(const Eigen::Vector3d& origin,
                                                                     const RayDirection& ray, double t_begin,
                                                                     double t_end, double t_last, float most,
                                                                     Kernel&& kernel, Run&& run,
                                                                     Segment segment) const {
  // Where the ray crosses block (bx, by, bz)'s far face on each axis (infinity where it runs
  // parallel to them), and how far apart the crossings of one axis' block faces are.
  const double db[3] = {kBlock * ray.t_delta[0], kBlock * ray.t_delta[1], kBlock * ray.t_delta[2]};
  double tb[3];
  const auto faces = [&](const int blk[3]) {
    for (int a = 0; a < 3; ++a) {
      if (ray.dir[a] == 0.0) {
        tb[a] = std::numeric_limits<double>::infinity();
        continue;
      }
      const int face = (ray.dir[a] > 0.0 ? blk[a] + 1 : blk[a]) << kBlockBits;
      tb[a] = (origin_[a] + res_ * face - origin[a]) * ray.inv[a];
    }
    return std::min({tb[0], tb[1], tb[2]});
  };
  const double t_after = t_begin + 1e-9;
  // The shortest stretch of t between two faces of one axis: at least a cell's length.
  const double t_cell = std::min({ray.t_delta[0], ray.t_delta[1], ray.t_delta[2]});
  double t = t_begin;
  int from[3] = {0, 0, 0};
  float value = 0.0f;  // the run's
  for (bool pending = false;; pending = true) {
    detail::CellWalk w;
    if (!detail::startCellWalk(origin_, res_, inv_res_, n_, origin, ray, t, t_end, segment, w)) return;
    // Runs also end two cells or more before the ray leaves the box (w.t1: the same for each
    // restart), so that every restart lies inside it and the walk takes its last cells.
    if (!pending) t_last = std::min(t_last, w.t1 - 2.0 * t_cell);
    if (pending && !run(std::uint64_t(detail::axisDistance(from, w.cell)), value)) return;
    // The block is looked up only when the ray enters another one (every few cells).
    int blk[3] = {w.cell[0] >> kBlockBits, w.cell[1] >> kBlockBits, w.cell[2] >> kBlockBits};
    BlockRef b = block(blk[0], blk[1], blk[2]);
    bool look = true;  // for a run from this cell: the first one past t_begin, or a block's first
    bool whole = false;
    double t_leave = -1.0;
    detail::walkCells<true>(
        w, n_,
        [&](double t_enter, double t_exit, int cx, int cy, int cz) {
          // t_enter < t_last first: with t_last at -infinity (traverse()) nothing else is computed.
          if (look && t_enter < t_last && t_enter > t_after) {
            look = false;
            if (!b.p && b.value <= most) {
              const double tl = faces(blk);
              const double to = tl < t_last ? tl : t_last;
              if (to > t_enter + kRunCells * t_cell) {
                t_leave = to, whole = tl < t_last, value = b.value;
                from[0] = cx, from[1] = cy, from[2] = cz;
                return false;
              }
            }
          }
          const float p = b.p ? b.p[inBlock(cx, cy, cz)] : b.value;
          return detail::visitCell(kernel, kNoCell, p, t_enter, t_exit, cx, cy, cz);
        },
        [&](int, int, int, int cx, int cy, int cz) {
          const int nbx = cx >> kBlockBits, nby = cy >> kBlockBits, nbz = cz >> kBlockBits;
          if (nbx == blk[0] && nby == blk[1] && nbz == blk[2]) return;
          blk[0] = nbx, blk[1] = nby, blk[2] = nbz;
          b = block(nbx, nby, nbz);
          look = true;
        });
    if (t_leave < 0.0) return;
    // On from block to block through those of the same value straight after, leaving each through
    // the face it meets first (where it leaves through an edge, two faces tie: it steps one axis,
    // then the other at the same t), and into the last one up to t_last.
    while (whole) {
      const int a = tb[0] < tb[1] ? (tb[0] < tb[2] ? 0 : 2) : (tb[1] < tb[2] ? 1 : 2);
      blk[a] += ray.dir[a] > 0.0 ? 1 : -1;
      if (unsigned(blk[a]) >= unsigned(nb_[a])) break;
      const BlockRef next = block(blk[0], blk[1], blk[2]);
      if (next.p || next.value != value) break;
      tb[a] += db[a];
      const double tl = std::min({tb[0], tb[1], tb[2]});
      whole = tl < t_last;
      t_leave = whole ? tl : t_last;
    }
    t = t_leave;
  }
}

}  // namespace vantage
