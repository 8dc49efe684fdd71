#pragma once
// Model quality against the ground truth.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "vantage/geometry.hpp"

namespace vantage {
namespace sim {
struct Mesh;
class Scene;
}  // namespace sim

/// Area-weighted random samples of the mesh surface. Faces looking straight down (normal z <
/// -0.99: the face an object rests on) are left out: no camera above the floor can see them.
std::vector<Eigen::Vector3f> sampleSurface(const sim::Mesh& mesh, std::size_t count, std::uint64_t seed);

/// Watertight and consistently oriented: every edge is traversed once in each direction, by two
/// triangles (no border, no edge shared by three or more, no flipped neighbour), and no triangle
/// repeats a vertex. An empty mesh is not closed.
bool isClosedSurface(const sim::Mesh& mesh);

struct SurfaceMetrics {
  double coverage = 0;        ///< share of ground-truth samples with a point within `radius`
  double accuracy_m = 0;      ///< mean distance model -> ground truth
  double completeness_m = 0;  ///< mean distance ground truth -> model
  double chamfer_m = 0;       ///< (accuracy + completeness) / 2
};

/// Share of `ground_truth` samples that have a point of `points` within `radius_m`.
double surfaceCoverage(const std::vector<Eigen::Vector3f>& ground_truth, const std::vector<Eigen::Vector3f>& points,
                       double radius_m);
/// Marks the `ground_truth` samples that have a point of `points` within `radius_m` in
/// `covered` (one flag per sample, sized on first use); returns how many are marked in all.
/// Coverage of clouds that come in batches, without keeping the earlier batches.
std::size_t markCovered(const std::vector<Eigen::Vector3f>& ground_truth, const std::vector<Eigen::Vector3f>& points,
                        double radius_m, std::vector<char>& covered, int threads = 1);
/// Precision, recall and F-score of points against a true surface at one distance threshold, as
/// reconstruction benchmarks report them (Knapitsch et al. 2017, "Tanks and Temples"): precision is
/// the share of points within the threshold of the surface, recall the share of the surface
/// (its samples) within the threshold of a point, F = 2 P R / (P + R).
struct FScore {
  double precision = 0;
  double recall = 0;
  double fscore = 0;
};

/// Precision, recall and F-score at fixed thresholds for points that arrive in batches.
/// Precision measures exact point-to-surface distances to every object of `scene` (the stand's
/// top is true surface too); recall counts the `surface_samples` (the target's) a point came near.
/// One distance query a point serves every threshold (searched to the largest: the nearest
/// surface within it is the one a search to a smaller threshold finds, so the figures are each
/// threshold's own).
class FScoreAccumulator {
 public:
  /// `threads` workers measure a batch; the figures are the same at any count.
  FScoreAccumulator(const sim::Scene& scene, const std::vector<Eigen::Vector3f>& surface_samples,
                    std::vector<double> thresholds_m, int threads = 1);
  void add(const std::vector<Eigen::Vector3f>& points);
  /// At thresholds_m[k].
  FScore result(std::size_t k = 0) const;

 private:
  const sim::Scene* scene_;
  const std::vector<Eigen::Vector3f>* samples_;
  std::vector<double> thresholds_m_;
  int threads_;
  std::size_t points_ = 0;
  std::vector<std::size_t> precise_, recalled_;
  std::vector<std::vector<char>> covered_;
};

/// Mean distance from each point of `from` to its nearest point of `to` (0 if either is empty);
/// the same at any thread count.
double meanNearestDistance(const std::vector<Eigen::Vector3f>& from, const std::vector<Eigen::Vector3f>& to,
                           int threads = 1);

/// Mean distance between where a cloud's points land under `T_a` and under `T_b` (points in the
/// camera frame; 0 for an empty cloud). A pose error as its points feel it: a rotation error moves
/// a point in proportion to its range, so at long range a pose with a larger camera translation
/// error can put the points nearer their place.
double meanPointDisplacement(const std::vector<Eigen::Vector3f>& points_camera, const Pose& T_a, const Pose& T_b);

SurfaceMetrics compareToGroundTruth(const std::vector<Eigen::Vector3f>& ground_truth,
                                    const std::vector<Eigen::Vector3f>& model, double radius_m);

}  // namespace vantage
