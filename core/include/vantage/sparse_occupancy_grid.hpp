#pragma once
// The map over a box in blocks of 8 x 8 x 8 cells, only where the map knows something: a block
// with no observed cell is absent and reads 0.5 (unknown). ViewRayCaster uses it instead of the
// dense OccupancyGrid where that would exceed its limit (a site-sized scene at a fine
// resolution): memory then grows with what was observed, not with the volume the views span.
// Same cells, origin and traversal arithmetic as OccupancyGrid, so the same scores.
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "vantage/occupancy_grid.hpp"

namespace vantage {

class SparseOccupancyGrid {
 public:
  static constexpr int kBlockBits = 3;  // 8^3 cells a block: 2 KiB, a few cache lines a ray crosses
  static constexpr int kBlock = 1 << kBlockBits;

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
  std::size_t blocks() const { return offset_.size(); }
  /// Cell values plus the block index (hash nodes counted at 32 bytes each).
  double memoryMiB() const { return (double(p_.size()) * sizeof(float) + 32.0 * double(offset_.size())) / (1 << 20); }
  /// Occupancy of cell (ix, iy, iz) of the box; 0.5 where nothing was observed.
  float at(int ix, int iy, int iz) const;

  /// As OccupancyGrid::traverse, except that a cell has no linear index: the kernel gets kNoCell.
  template <class Kernel>
  void traverse(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_begin, double t_end,
                Kernel&& kernel) const {
    traverse(origin, RayDirection(dir, res_), t_begin, t_end, kernel);
  }
  /// Always walks with masks: its blocks are what the map knows, a few MiB (kWalk is for callers
  /// generic over both snapshots).
  template <Walk kWalk = Walk::BySize, class Kernel>
  void traverse(const Eigen::Vector3d& origin, const RayDirection& ray, double t_begin, double t_end, Kernel&& kernel,
                Segment segment = Segment::Clip) const;

 private:
  static std::uint64_t blockKey(int bx, int by, int bz) {
    return (std::uint64_t(std::uint32_t(bx)) << 42) | (std::uint64_t(std::uint32_t(by)) << 21) | std::uint32_t(bz);
  }
  /// The block's first value, or nullptr where the block is absent.
  const float* block(int bx, int by, int bz) const {
    const auto it = offset_.find(blockKey(bx, by, bz));
    return it == offset_.end() ? nullptr : p_.data() + it->second;
  }
  static int inBlock(int x, int y, int z) {
    return (((z & (kBlock - 1)) << kBlockBits | (y & (kBlock - 1))) << kBlockBits) | (x & (kBlock - 1));
  }

  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double res_ = 1.0, inv_res_ = 1.0;
  int n_[3] = {0, 0, 0};
  std::unordered_map<std::uint64_t, std::size_t> offset_;  // block key -> its first value in p_
  std::vector<float> p_;
  std::uint64_t revision_ = 0;
};

template <Walk, class Kernel>
void SparseOccupancyGrid::traverse(const Eigen::Vector3d& origin, const RayDirection& ray, double t_begin, double t_end,
                                   Kernel&& kernel, Segment segment) const {
  detail::CellWalk w;
  if (!detail::startCellWalk(origin_, res_, inv_res_, n_, origin, ray, t_begin, t_end, segment, w)) return;
  // The block is looked up only when the ray enters another one (every few cells).
  int bx = w.cell[0] >> kBlockBits, by = w.cell[1] >> kBlockBits, bz = w.cell[2] >> kBlockBits;
  const float* b = block(bx, by, bz);
  detail::walkCells<true>(
      w, n_,
      [&](double t_enter, double t_exit, int cx, int cy, int cz) {
        return kernel(kNoCell, b ? b[inBlock(cx, cy, cz)] : 0.5f, t_enter, t_exit);
      },
      [&](int, int, int, int cx, int cy, int cz) {
        const int nbx = cx >> kBlockBits, nby = cy >> kBlockBits, nbz = cz >> kBlockBits;
        if (nbx == bx && nby == by && nbz == bz) return;
        bx = nbx, by = nby, bz = nbz;
        b = block(bx, by, bz);
      });
}

}  // namespace vantage
