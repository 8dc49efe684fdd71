#pragma once
// Model quality against the ground truth.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace vantage {
namespace sim {
struct Mesh;
}

/// Area-weighted random samples of the mesh surface. Faces looking straight down (normal z <
/// -0.99: the face an object rests on) are left out: no camera above the floor can see them.
std::vector<Eigen::Vector3f> sampleSurface(const sim::Mesh& mesh, std::size_t count, std::uint64_t seed);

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
                        double radius_m, std::vector<char>& covered);
SurfaceMetrics compareToGroundTruth(const std::vector<Eigen::Vector3f>& ground_truth,
                                    const std::vector<Eigen::Vector3f>& model, double radius_m);

}  // namespace vantage
