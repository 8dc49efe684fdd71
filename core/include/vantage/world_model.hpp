#pragma once
// The world model: an OctoMap occupancy octree (thesis §3.1; docs/method.md).
#include <Eigen/Core>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "vantage/geometry.hpp"

namespace octomap {
class OcTree;
}

namespace vantage {

struct MapOptions {
  double resolution_m = 0.025;  ///< leaf edge; the thesis' map appears to be 2.5 cm
  double prob_hit = 0.7;        ///< P(occupied | hit), OctoMap's default
  double prob_miss = 0.4;       ///< P(occupied | ray passed), OctoMap's default
  double clamp_min = 0.1192;    ///< lower clamping of the leaf probability
  double clamp_max = 0.971;     ///< upper clamping
  double max_range_m = -1.0;    ///< rays longer than this are truncated (no hit); < 0: unlimited
};

class WorldModel {
 public:
  explicit WorldModel(const MapOptions& options = {});
  ~WorldModel();
  WorldModel(WorldModel&&) noexcept;
  WorldModel& operator=(WorldModel&&) noexcept;

  /// Log-odds update along every ray from `sensor_origin_world` to each point (world frame):
  /// misses along the ray, a hit at its end point. L(n|z1:t) = L(n|z1:t-1) + L(n|zt), clamped.
  /// Same map as OctoMap's insertPointCloud (each touched cell updated once; a cell both passed
  /// and hit counts as a hit), with the key rays computed on `threads` workers.
  void insertCloud(const std::vector<Eigen::Vector3f>& points_world, const Eigen::Vector3d& sensor_origin_world,
                   int threads = 1);
  /// OctoMap's own insertPointCloud, single-threaded: the reference insertCloud is checked against.
  void insertCloudReference(const std::vector<Eigen::Vector3f>& points_world,
                            const Eigen::Vector3d& sensor_origin_world);

  /// Sets the leaf containing `p_world` to `probability` (clamped), e.g. for a prior map or a
  /// hand-built test map. Call finishEdits() after a batch of edits.
  void setCell(const Eigen::Vector3d& p_world, double probability);
  /// Propagates edits to the inner nodes and bumps the revision.
  void finishEdits();

  /// Occupancy probability of the leaf containing `p_world`; 0.5 when never observed.
  double occupancy(const Eigen::Vector3d& p_world) const;
  bool isObserved(const Eigen::Vector3d& p_world) const;

  /// Leaves whose centre lies inside `box` and that were never observed.
  std::size_t countUnknown(const Box3d& box) const;
  /// Number of leaf cells whose centre lies inside `box`.
  std::size_t countCells(const Box3d& box) const;
  /// The centres of those cells (x fastest, then y, then z).
  std::vector<Eigen::Vector3d> cellCentres(const Box3d& box) const;

  /// Incremented by every map update; lets consumers cache snapshots (see OccupancyGrid).
  std::uint64_t revision() const { return revision_; }
  const MapOptions& options() const { return options_; }
  double resolution() const { return options_.resolution_m; }
  /// Bounding box of everything observed so far (empty box when nothing is).
  Box3d observedBounds() const;

  /// The map in OctoMap's binary (.bt) format, byte for byte what OcTree::writeBinaryConst writes.
  void writeBinary(std::ostream& out) const;
  /// Writes OctoMap's binary format (.bt: maximum-likelihood occupied/free), atomically.
  void saveBinary(const std::string& path) const;
  /// Loads a .bt file; throws IoError with the path when it is missing or not an OcTree.
  static WorldModel loadBinary(const std::string& path, const MapOptions& options = {});

  const octomap::OcTree& octree() const { return *tree_; }

 private:
  MapOptions options_;
  std::unique_ptr<octomap::OcTree> tree_;
  std::uint64_t revision_ = 0;
};

}  // namespace vantage
