#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace vantage {

/// The exact nearest points of a cloud, found on a uniform grid of cells. The points are
/// bucketed in cell order (a counting sort), and a search scans the cells around its query's,
/// ring by ring, until the k-th nearest found lies nearer than any point outside the rings.
///
/// Squared distances are computed as nanoflann's L2 does (in float, dx² + dy² + dz² added in that
/// order) and a point is taken only below the k-th found (below the largest float while fewer
/// are found), so the k nearest distances are the ones a k-d tree search returns; among equally
/// near points the two may pick others. Building it is a few passes over the points, where a k-d
/// tree sorts them on one thread (1.7-2.6 s for the 6 M points of the facade mission's model).
class NearestPoints {
 public:
  /// Point i's x, y, z are `xyz[i * stride]`, `xyz[i * stride + 1]`, `xyz[i * stride + 2]`,
  /// i < n (stride 3 for Eigen::Vector3f, 4 for PCL's PointXYZ). Points that are not finite are
  /// left out: no search of nanoflann's returns them either. `cell_m` > 0 gives the cells' width,
  /// otherwise it is chosen so that a cell of a surface holds about `k_hint` / 2 points; either
  /// grows where the cells would outnumber twice the points. Throws std::length_error past 2^32
  /// finite points.
  NearestPoints(const float* xyz, std::size_t n, std::size_t stride, std::size_t k_hint, double cell_m = 0);

  /// The squared distances from `q` (x, y, z) to its k nearest points, ascending, into `d2`:
  /// fewer where fewer points lie at a finite distance, none for a query that is not finite.
  /// Made for queries among the points (a cloud's own): one far from all of them scans ring
  /// after ring of cells, where a k-d tree would prune. With `max_rings`, it gives up (false,
  /// `d2` empty) where the answer needs rings of cells beyond that many around the query's.
  bool nearest(const float* q, std::size_t k, std::vector<float>& d2, std::size_t max_rings = std::size_t(-1)) const;

  /// Whether a point lies within `radius` of `q`, as a nearest-point search says it: the square
  /// root, in double, of nanoflann's float squared distance at most `radius`. Only the cells the
  /// radius reaches are scanned, so it suits queries far from every point too; a cell width near
  /// the radius (`cell_m`) scans the fewest points.
  bool within(const float* q, double radius) const;
  /// The cells' width (m).
  double cell() const { return cell_; }
  /// The finite points kept.
  std::size_t size() const { return points_.size() / 3; }

 private:
  long cellAlong(int axis, double x) const;  // the cell holding coordinate x, clamped to the grid
  std::size_t cellIndex(const double c[3]) const;
  double lo_[3] = {0, 0, 0};
  double cell_ = 1;
  long n_[3] = {0, 0, 0};
  std::vector<float> points_;         // x, y, z of each kept point, in cell order
  std::vector<std::uint32_t> first_;  // cell k holds points [first_[k], first_[k + 1])
};

}  // namespace vantage
