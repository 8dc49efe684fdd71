#include "vantage/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <nanoflann.hpp>
#include <random>

#include "vantage/nearest_points.hpp"
#include "vantage/parallel.hpp"
#include "vantage/sim/scene.hpp"

namespace vantage {

namespace {
struct Cloud {
  const std::vector<Eigen::Vector3f>& pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  float kdtree_get_pt(std::size_t i, std::size_t d) const { return pts[i][static_cast<int>(d)]; }
  template <class B>
  bool kdtree_get_bbox(B&) const {
    return false;
  }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Cloud>, Cloud, 3>;

// Distance from each query to its nearest point of `cloud` (infinity when the cloud is empty), as
// nanoflann's k-d tree gives it. The points are bucketed on a grid of cells (NearestPoints, the
// tree's distances) and each query scans the rings of cells around its own: building a tree
// sorts every point on one thread (about 2 s for a 5.9 M point model whose completeness asks
// 20,000 queries). A query whose answer lies beyond kMaxRings rings (far from every point, inside
// a hollow of the cloud) or that is not finite asks the tree, built only for those.
std::vector<double> nearestDistances(const std::vector<Eigen::Vector3f>& queries,
                                     const std::vector<Eigen::Vector3f>& cloud, int threads = 1) {
  constexpr std::size_t kMaxRings = 16;  // (2 * 16 + 1)^3 cells at most a query
  std::vector<double> out(queries.size(), std::numeric_limits<double>::infinity());
  if (cloud.empty()) return out;
  std::vector<char> to_tree(queries.size(), 0);
  {
    const NearestPoints near(cloud[0].data(), cloud.size(), 3, 1);
    parallelFor(queries.size(), threads, [&](std::size_t begin, std::size_t end) {
      std::vector<float> d2;
      for (std::size_t i = begin; i < end; ++i) {
        const bool found = near.nearest(queries[i].data(), 1, d2, kMaxRings) && !d2.empty();
        if (found) out[i] = std::sqrt(double(d2[0]));
        to_tree[i] = !found;
      }
    });
  }
  if (std::find(to_tree.begin(), to_tree.end(), char(1)) == to_tree.end()) return out;
  Cloud adaptor{cloud};
  Tree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  parallelFor(queries.size(), threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      if (!to_tree[i]) continue;
      std::size_t idx;
      float d2;
      nanoflann::KNNResultSet<float> rs(1);
      rs.init(&idx, &d2);
      tree.findNeighbors(rs, queries[i].data(), nanoflann::SearchParams());
      out[i] = std::sqrt(double(d2));
    }
  });
  return out;
}

}  // namespace

bool isClosedSurface(const sim::Mesh& mesh) {
  if (mesh.triangles.empty()) return false;
  // Directed edges (a, b) as one 64-bit key each; closed means each appears once and so does (b, a).
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * mesh.triangles.size());
  const auto key = [](int a, int b) { return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b); };
  for (const Eigen::Vector3i& t : mesh.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return false;
    for (int k = 0; k < 3; ++k) edges.push_back(key(t[k], t[(k + 1) % 3]));
  }
  std::sort(edges.begin(), edges.end());
  if (std::adjacent_find(edges.begin(), edges.end()) != edges.end()) return false;
  for (const std::uint64_t e : edges)
    if (!std::binary_search(edges.begin(), edges.end(), key(int(e & 0xffffffffu), int(e >> 32)))) return false;
  return true;
}

std::vector<Eigen::Vector3f> sampleSurface(const sim::Mesh& mesh, std::size_t count, std::uint64_t seed) {
  std::vector<double> cum;
  std::vector<int> tri;
  double total = 0;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    const Eigen::Vector3f n =
        (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    const double a = 0.5 * n.norm();
    if (a <= 0 || n.z() / n.norm() < -0.99f) continue;
    total += a;
    cum.push_back(total);
    tri.push_back(static_cast<int>(i));
  }
  std::vector<Eigen::Vector3f> out;
  if (cum.empty()) return out;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  out.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t j = std::lower_bound(cum.begin(), cum.end(), u(rng) * total) - cum.begin();
    const auto& t = mesh.triangles[tri[std::min(j, tri.size() - 1)]];
    double a = u(rng), b = u(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Eigen::Vector3f& p0 = mesh.vertices[t[0]];
    out.push_back(p0 + float(a) * (mesh.vertices[t[1]] - p0) + float(b) * (mesh.vertices[t[2]] - p0));
  }
  return out;
}

double surfaceCoverage(const std::vector<Eigen::Vector3f>& gt, const std::vector<Eigen::Vector3f>& pts, double radius) {
  if (gt.empty()) return 0.0;
  std::vector<char> covered;
  return double(markCovered(gt, pts, radius, covered)) / double(gt.size());
}

std::size_t markCovered(const std::vector<Eigen::Vector3f>& gt, const std::vector<Eigen::Vector3f>& pts, double radius,
                        std::vector<char>& covered, int threads) {
  covered.resize(gt.size(), 0);
  if (!pts.empty()) {
    // A grid of cells about the radius wide over the points: a sample scans the few cells its
    // radius reaches, whether a point lies there or not, where a k-d tree over every point near
    // the target (built on one thread) was most of the evaluation's time on a large scene.
    const NearestPoints near(pts[0].data(), pts.size(), 3, 1, radius > 0 ? radius * 1.01 : 0.0);
    parallelFor(gt.size(), threads, [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i)
        if (!covered[i] && near.within(gt[i].data(), radius)) covered[i] = 1;
    });
  }
  return std::size_t(std::count(covered.begin(), covered.end(), char(1)));
}

FScoreAccumulator::FScoreAccumulator(const sim::Scene& scene, const std::vector<Eigen::Vector3f>& surface_samples,
                                     std::vector<double> thresholds_m, int threads)
    : scene_(&scene),
      samples_(&surface_samples),
      thresholds_m_(std::move(thresholds_m)),
      threads_(threads),
      precise_(thresholds_m_.size(), 0),
      recalled_(thresholds_m_.size(), 0),
      covered_(thresholds_m_.size()) {}

void FScoreAccumulator::add(const std::vector<Eigen::Vector3f>& points) {
  if (thresholds_m_.empty()) return;
  points_ += points.size();
  const double reach = *std::max_element(thresholds_m_.begin(), thresholds_m_.end());
  std::vector<double> d(points.size());  // per point, so the counts are the same at any split
  parallelFor(points.size(), threads_, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) d[i] = scene_->distanceToSurface(points[i], reach);
  });
  for (std::size_t k = 0; k < thresholds_m_.size(); ++k) {
    // What distanceToSurface(p, t) <= t would say: it finds a surface only under float(t).
    const double t = thresholds_m_[k], under = double(float(t));
    precise_[k] += std::size_t(std::count_if(d.begin(), d.end(), [&](double x) { return x < under && x <= t; }));
    recalled_[k] = markCovered(*samples_, points, t, covered_[k], threads_);
  }
}

double meanNearestDistance(const std::vector<Eigen::Vector3f>& from, const std::vector<Eigen::Vector3f>& to,
                           int threads) {
  if (from.empty() || to.empty()) return 0.0;
  double sum = 0;
  for (double x : nearestDistances(from, to, threads)) sum += x;
  return sum / double(from.size());
}

FScore FScoreAccumulator::result(std::size_t k) const {
  FScore f;
  if (k >= thresholds_m_.size()) return f;
  if (points_ > 0) f.precision = double(precise_[k]) / double(points_);
  if (!samples_->empty()) f.recall = double(recalled_[k]) / double(samples_->size());
  if (f.precision + f.recall > 0) f.fscore = 2 * f.precision * f.recall / (f.precision + f.recall);
  return f;
}

double meanPointDisplacement(const std::vector<Eigen::Vector3f>& points_camera, const Pose& T_a, const Pose& T_b) {
  if (points_camera.empty()) return 0.0;
  // One map from camera to displacement: (T_a - T_b) p, linear part and offset.
  const Eigen::Matrix3d dR = T_a.linear() - T_b.linear();
  const Eigen::Vector3d dt = T_a.translation() - T_b.translation();
  double sum = 0.0;
  for (const Eigen::Vector3f& p : points_camera) sum += (dR * p.cast<double>() + dt).norm();
  return sum / double(points_camera.size());
}

SurfaceMetrics compareToGroundTruth(const std::vector<Eigen::Vector3f>& gt, const std::vector<Eigen::Vector3f>& model,
                                    double radius) {
  SurfaceMetrics m;
  if (gt.empty() || model.empty()) return m;
  const auto d_gt = nearestDistances(gt, model);
  const auto d_model = nearestDistances(model, gt);
  m.coverage = double(std::count_if(d_gt.begin(), d_gt.end(), [&](double x) { return x <= radius; })) / gt.size();
  for (double x : d_model) m.accuracy_m += x;
  for (double x : d_gt) m.completeness_m += x;
  m.accuracy_m /= double(d_model.size());
  m.completeness_m /= double(d_gt.size());
  m.chamfer_m = 0.5 * (m.accuracy_m + m.completeness_m);
  return m;
}

}  // namespace vantage
