// The thesis' future work (§7.1): register every cloud starting from the UAV's recorded pose,
// refine all of them at once against each other and the pose priors (or one by one with ICP or
// GICP against the model built so far), fuse, voxel-filter, remove outliers, mesh.
#include <ceres/ceres.h>
#include <pcl/common/centroid.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>
#include <pcl/surface/marching_cubes.h>
#include <spdlog/spdlog.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nanoflann.hpp>
#include <unordered_map>

#include "vantage/context.hpp"
#include "vantage/io.hpp"
#include "vantage/nearest_points.hpp"
#include "vantage/parallel.hpp"
#include "vantage/progress.hpp"
#include "vantage/roles/modeler.hpp"
#include "vantage/version.hpp"

namespace vantage::modeler {

namespace {
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// A box as pcl::CropBox tests it: in float, a point on a face inside.
struct FloatBox {
  explicit FloatBox(const Box3d& b) : lo(b.min().cast<float>()), hi(b.max().cast<float>()) {}
  bool contains(const pcl::PointXYZ& p) const {
    return !(p.x < lo.x() || p.y < lo.y() || p.z < lo.z() || p.x > hi.x() || p.y > hi.y() || p.z > hi.z());
  }
  Eigen::Vector3f lo, hi;
};

Cloud::Ptr voxel(const Cloud::Ptr& in, float leaf) {
  Cloud::Ptr out(new Cloud);
  pcl::VoxelGrid<pcl::PointXYZ> vg;
  vg.setInputCloud(in);
  vg.setLeafSize(leaf, leaf, leaf);
  vg.filter(*out);
  return out;
}

Cloud::Ptr crop(const Cloud::Ptr& in, const Box3d& box) {
  const FloatBox keep(box);
  Cloud::Ptr out(new Cloud);
  for (const auto& p : *in)
    if (keep.contains(p)) out->push_back(p);
  return out;
}

// PCL's k-d tree search with nanoflann behind it. PCL's own (FLANN) enters an OpenMP parallel
// region for every single query; over a GICP's correspondence and covariance searches that
// overhead was half the modeller's time.
class NanoflannSearch : public pcl::search::KdTree<pcl::PointXYZ> {
 public:
  NanoflannSearch() : pcl::search::KdTree<pcl::PointXYZ>(true) {}
  void setInputCloud(const PointCloudConstPtr& cloud, const IndicesConstPtr& indices = IndicesConstPtr()) override {
    if (indices) throw std::logic_error("NanoflannSearch: index subsets are not supported");
    input_ = cloud;
    adaptor_.cloud = cloud.get();
    index_ = std::make_unique<Index>(3, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    index_->buildIndex();
  }
  int nearestKSearch(const pcl::PointXYZ& p, int k, pcl::Indices& idx, std::vector<float>& d2) const override {
    idx.resize(std::size_t(k));
    d2.resize(std::size_t(k));
    const std::size_t n = index_->knnSearch(p.data, std::size_t(k), idx.data(), d2.data());
    idx.resize(n);
    d2.resize(n);
    return int(n);
  }
  // The nearest point at a squared distance of at most r2, as the k = 1 search finds it when it
  // lies that near (the same visits in the same order, only branches beyond r2 cut); false when
  // none does.
  bool nearestWithin(const pcl::PointXYZ& p, double r2, int& idx, float& d2) const {
    // The least float above every float <= r2: `d < bound` exactly when d <= r2.
    float f = float(r2);
    if (double(f) > r2) f = std::nextafter(f, 0.0f);
    nanoflann::KNNResultSet<float, int> found(1);
    found.init(&idx, &d2);
    d2 = std::nextafter(f, std::numeric_limits<float>::infinity());  // the search's first bound
    index_->findNeighbors(found, p.data, nanoflann::SearchParams());
    return found.size() == 1;
  }
  int radiusSearch(const pcl::PointXYZ&, double, pcl::Indices&, std::vector<float>&, unsigned int) const override {
    throw std::logic_error("NanoflannSearch: radius search is not used by GICP");
  }

 private:
  struct Adaptor {
    const Cloud* cloud = nullptr;
    std::size_t kdtree_get_point_count() const { return cloud->size(); }
    float kdtree_get_pt(std::size_t i, std::size_t d) const { return (*cloud)[i].data[d]; }
    template <class B>
    bool kdtree_get_bbox(B&) const {
      return false;
    }
  };
  using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Adaptor>, Adaptor, 3, int>;
  Adaptor adaptor_;
  std::unique_ptr<Index> index_;
};

// PCL's statistical outlier removal (statistical_outlier_removal.hpp, the same arithmetic: a
// point's mean distance to its k nearest neighbours, dropped above the mean of those plus
// `std_mul` standard deviations) on the threads. PCL's own builds a FLANN tree, which opens an
// OpenMP region for each of the fused model's 125,000 queries (0.64 s of the demo's model stage),
// and its filter does not let the search be replaced. The neighbours come from a grid
// (NearestPoints: the k-d tree's distances), built in a few passes over the points where a k-d
// tree sorted the facade mission's 6.1 M on one thread (1.7-2.6 s; its fusion 9.2 -> 5.9 s).
Cloud::Ptr removeOutliers(const Cloud::Ptr& in, int k, double std_mul, int threads) {
  const std::size_t want = std::size_t(k) + 1;  // [0]: the point itself
  const NearestPoints near(in->empty() ? nullptr : (*in)[0].data, in->size(), sizeof(pcl::PointXYZ) / sizeof(float),
                           want);
  std::vector<float> mean_distance(in->size(), 0.f);
  std::vector<char> valid(in->size(), 0);
  parallelFor(in->size(), threads, [&](std::size_t begin, std::size_t end) {
    std::vector<float> d2;
    for (std::size_t i = begin; i < end; ++i) {
      const pcl::PointXYZ& p = (*in)[i];
      near.nearest(p.data, want, d2);  // none for a point that is not finite
      if (d2.empty()) continue;
      double sum = 0.0;
      for (std::size_t j = 1; j < d2.size(); ++j) sum += std::sqrt(double(d2[j]));
      mean_distance[i] = float(sum / k);
      valid[i] = 1;
    }
  });
  double sum = 0, sq_sum = 0;
  for (float d : mean_distance) sum += d, sq_sum += d * d;
  const double n = double(std::count(valid.begin(), valid.end(), char(1)));
  const double threshold = sum / n + std_mul * std::sqrt((sq_sum - sum * sum / n) / (n - 1));
  Cloud::Ptr out(new Cloud);
  for (std::size_t i = 0; i < in->size(); ++i)
    if (!(mean_distance[i] > threshold)) out->push_back((*in)[i]);  // as PCL: a NaN threshold keeps all
  return out;
}

using Gicp = pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>;
constexpr double kGicpEpsilon = 0.001;  // PCL's default, which Gicp is left at

// GICP's per-point covariance (PCL's computeCovariances, gicp.hpp, with the same arithmetic:
// float products summed in double, the two largest singular values set to 1 and the smallest to
// epsilon) of `p` from its k nearest points of the tree. `nn` and `d2` are scratch.
Eigen::Matrix3d gicpCovariance(const pcl::PointXYZ& p, const NanoflannSearch& tree, int k, double epsilon,
                               pcl::Indices& nn, std::vector<float>& d2) {
  const Cloud& cloud = *tree.getInputCloud();
  tree.nearestKSearch(p, k, nn, d2);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int j = 0; j < k; ++j) {
    const pcl::PointXYZ& q = cloud[std::size_t(nn[std::size_t(j)])];
    for (int a = 0; a < 3; ++a) {
      mean[a] += q.data[a];
      for (int b = 0; b <= a; ++b) cov(a, b) += q.data[a] * q.data[b];
    }
  }
  mean /= double(k);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b <= a; ++b) {
      cov(a, b) = cov(a, b) / double(k) - mean[a] * mean[b];
      cov(b, a) = cov(a, b);
    }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU);
  const Eigen::Matrix3d& U = svd.matrixU();
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d col = U.col(a);
    c += (a == 2 ? epsilon : 1.0) * col * col.transpose();
  }
  return c;
}

// The covariances of all of `at` (the tree's points their neighbours). Each point's is
// independent of the others', so they are computed on the mission's threads and come out the
// same at any thread count.
Gicp::MatricesVectorPtr gicpCovariances(const Cloud& at, const NanoflannSearch& tree, int k, double epsilon,
                                        int threads) {
  auto out = std::make_shared<Gicp::MatricesVector>(at.size());
  parallelFor(at.size(), threads, [&](std::size_t begin, std::size_t end) {
    pcl::Indices nn;
    std::vector<float> d2;
    for (std::size_t i = begin; i < end; ++i) (*out)[i] = gicpCovariance(at[i], tree, k, epsilon, nn, d2);
  });
  return out;
}

// std::lround for |x| < 2^31, inline: libm's call was a third of the volume's fusion. x - i is
// exact (the fraction of a float), so halves round away from zero exactly as lround does.
inline long roundHalfAway(float x) {
  const long i = long(x);
  const float f = x - float(i);
  return i + long(f >= 0.5f) - long(f <= -0.5f);
}

// Four lanes of x, y, z (and an idle one), as one SSE register holds them (GCC's and Clang's
// vector extensions: each lane rounds as the scalar operation would).
using F4 = float __attribute__((vector_size(16)));
using I4 = std::int32_t __attribute__((vector_size(16)));
using U4 = std::uint32_t __attribute__((vector_size(16)));

// A truncated signed distance field over the target box (Curless & Levoy's weighted average,
// as KinectFusion fuses depth images). Away from every point a voxel is free where a ray crossed
// it before its point, hidden where it lay only behind points (inside the object, or in its
// shadow), and outside where no ray came (above the object, where only rays without a return
// pass). Marching cubes of it, with hidden voxels inside and everything beyond the box outside,
// is a closed surface: what no camera saw (the face the object stands on) is closed by the
// boundary of the space they saw empty, as a visual hull would.
class TsdfVolume {
 public:
  TsdfVolume(const Box3d& box, double voxel_m, double truncation_m)
      : origin_(box.min().cast<float>()), voxel_(float(voxel_m)), trunc_(float(truncation_m)) {
    int points[3];
    for (int a = 0; a < 3; ++a) points[a] = std::max(2, int(std::ceil(box.sizes()[a] / voxel_m)) + 1);
    lattice_.origin = F4{origin_.x(), origin_.y(), origin_.z(), 0.0f};
    lattice_.voxel = F4{voxel_, voxel_, voxel_, 1.0f};
    lattice_.n = I4{points[0], points[1], points[2], 1};
    lattice_.nx = std::size_t(points[0]);
    lattice_.nxy = std::size_t(points[0]) * std::size_t(points[1]);
    const std::size_t cells = lattice_.nxy * std::size_t(points[2]);
    sum_um_.assign(cells, 0);
    count_.assign(cells, 0);
    free_.assign(cells, 0);
  }

  // Integer sums add up the same in any order: volumes filled on separate threads and merged
  // give the field of one filled in sequence.
  void merge(const TsdfVolume& other) {
    for (std::size_t c = 0; c < sum_um_.size(); ++c) {
      sum_um_[c] += other.sum_um_[c];
      count_[c] += other.count_[c];
      free_[c] |= other.free_[c];
    }
  }

  // Samples each ray through the box, every voxel away from its point and every half voxel near
  // it (a voxel met twice in a row counts once).
  void integrate(const Cloud& points, const Eigen::Vector3f& eye) {
    // Everything the samples read, in locals: a store through a char may alias any member, and
    // the compiler reloaded them all after each (the same samples; the demo's 0.675 -> 0.637 s).
    const Lattice g = lattice_;
    const float voxel = voxel_, step = 0.5f * voxel_, trunc = trunc_;
    char* const marks = free_.data();
    std::int64_t* const sums = sum_um_.data();
    std::uint32_t* const counts = count_.data();
    const F4 eye4 = {eye.x(), eye.y(), eye.z(), 0.0f};
    for (const auto& q : points) {
      const Eigen::Vector3f p = q.getVector3fMap();
      const Eigen::Vector3f d = p - eye;
      const float length = d.norm();
      if (!(length > 0)) continue;
      const Eigen::Vector3f dir = d / length;
      float t0 = 0, t1 = std::numeric_limits<float>::max();
      if (!clip(eye, dir, t0, t1)) continue;
      const F4 dir4 = {dir.x(), dir.y(), dir.z(), 0.0f};
      std::size_t last = std::size_t(-1);
      for (float t = t0; t <= t1; t += (std::abs(length - t) > 2 * trunc ? voxel : step)) {
        const F4 t4 = {t, t, t, t};
        const std::size_t c = g.cellAt(eye4 + t4 * dir4);
        if (c == std::size_t(-1) || c == last) continue;
        last = c;
        const float sdf = length - t;
        if (sdf > trunc) {
          marks[c] |= kFree;
        } else if (sdf < -trunc) {
          marks[c] |= kHidden;
        } else {
          sums[c] += roundHalfAway(std::max(sdf, -trunc) * 1e6f);
          ++counts[c];
        }
      }
    }
  }

  // The field at grid point (i, j, k): positive outside the object.
  float value(int i, int j, int k) const {
    if (i < 0 || j < 0 || k < 0 || i >= n(0) || j >= n(1) || k >= n(2)) return trunc_;
    const std::size_t c = lattice_.index(i, j, k);
    if (count_[c] > 0) return float(double(sum_um_[c]) * 1e-6 / double(count_[c]));
    return free_[c] == kHidden ? -trunc_ : trunc_;
  }

  sim::Mesh extract() const;
  std::size_t cells() const { return count_.size(); }

 private:
  int n(int axis) const { return lattice_.n[axis]; }  // grid points along an axis
  // Clips [t0, t1] of the ray to the grid's box (slab test); false when it misses.
  bool clip(const Eigen::Vector3f& o, const Eigen::Vector3f& dir, float& t0, float& t1) const {
    for (int a = 0; a < 3; ++a) {
      const float lo = origin_[a] - 0.5f * voxel_, hi = origin_[a] + (float(n(a)) - 0.5f) * voxel_;
      if (std::abs(dir[a]) < 1e-12f) {
        if (o[a] < lo || o[a] > hi) return false;
        continue;
      }
      float a0 = (lo - o[a]) / dir[a], a1 = (hi - o[a]) / dir[a];
      if (a0 > a1) std::swap(a0, a1);
      t0 = std::max(t0, a0);
      t1 = std::min(t1, a1);
    }
    return t0 <= t1;
  }

  Eigen::Vector3f origin_;
  float voxel_, trunc_;
  // The grid's points as the samples find them: the fourth lane idles (0 / 1, index 0 of 1).
  struct Lattice {
    F4 origin, voxel;
    I4 n;
    std::size_t nx = 0, nxy = 0;
    // The cell nearest x (std::lround of (x - origin) / voxel on each axis, the three at once:
    // the same quotients as one by one, rounded as roundHalfAway does); -1 outside the grid.
    std::size_t cellAt(const F4& x) const {
      const F4 y = (x - origin) / voxel;
      I4 ijk = __builtin_convertvector(y, I4);
      const F4 fraction = y - __builtin_convertvector(ijk, F4);
      ijk -= fraction >= F4{0.5f, 0.5f, 0.5f, 0.5f};  // a true lane is -1
      ijk += fraction <= F4{-0.5f, -0.5f, -0.5f, -0.5f};
      const U4 outside = U4(ijk) >= U4(n);  // a negative index is a large unsigned one
      if (outside[0] | outside[1] | outside[2]) return std::size_t(-1);
      return index(ijk[0], ijk[1], ijk[2]);
    }
    // Grid point (i, j, k)'s cell, for i, j, k inside the grid.
    std::size_t index(int i, int j, int k) const { return std::size_t(k) * nxy + std::size_t(j) * nx + std::size_t(i); }
  };
  Lattice lattice_;
  std::vector<std::int64_t> sum_um_;  // signed distances in micrometres, summed (64 bits: no count overflows)
  std::vector<std::uint32_t> count_;
  static constexpr char kFree = 1, kHidden = 2;
  std::vector<char> free_;  // kFree: a ray crossed it before its point; kHidden: behind a point
};

// Marching cubes (PCL's tables and corner order) over the grid grown by one point each side, so
// the field's outside border closes the surface. A vertex on a grid edge is shared by the cubes
// around that edge, which makes the mesh watertight.
sim::Mesh TsdfVolume::extract() const {
  // PCL's corner order (marching_cubes.hpp): x, z, y offsets of corners 0-7, and the edges' corners.
  static constexpr int kCorner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1},
                                        {0, 1, 0}, {1, 1, 0}, {1, 1, 1}, {0, 1, 1}};
  static constexpr int kEdge[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                       {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  sim::Mesh mesh;
  std::unordered_map<std::uint64_t, int> vertex_of_edge;
  const auto gridKey = [&](int i, int j, int k) {
    return (std::uint64_t(k + 1) * std::uint64_t(n(1) + 2) + std::uint64_t(j + 1)) * std::uint64_t(n(0) + 2) +
           std::uint64_t(i + 1);
  };
  for (int k = -1; k < n(2); ++k)
    for (int j = -1; j < n(1); ++j)
      for (int i = -1; i < n(0); ++i) {
        float f[8];
        int cube = 0;
        for (int c = 0; c < 8; ++c) {
          f[c] = value(i + kCorner[c][0], j + kCorner[c][1], k + kCorner[c][2]);
          if (f[c] < 0) cube |= 1 << c;
        }
        if (pcl::edgeTable[cube] == 0) continue;
        int vertex[12];
        for (int e = 0; e < 12; ++e) {
          if (!(pcl::edgeTable[cube] & (1u << e))) continue;
          const int* a = kCorner[kEdge[e][0]];
          const int* b = kCorner[kEdge[e][1]];
          const std::uint64_t ka = gridKey(i + a[0], j + a[1], k + a[2]), kb = gridKey(i + b[0], j + b[1], k + b[2]);
          const int axis = a[0] != b[0] ? 0 : a[1] != b[1] ? 1 : 2;
          const std::uint64_t key = 3 * std::min(ka, kb) + std::uint64_t(axis);
          auto [it, fresh] = vertex_of_edge.emplace(key, int(mesh.vertices.size()));
          if (fresh) {
            const float fa = f[kEdge[e][0]], fb = f[kEdge[e][1]];
            const float s = fa == fb ? 0.5f : fa / (fa - fb);
            Eigen::Vector3f pa, pb;
            for (int x = 0; x < 3; ++x) {
              const int ga = (x == 0 ? i : x == 1 ? j : k) + a[x], gb = (x == 0 ? i : x == 1 ? j : k) + b[x];
              pa[x] = origin_[x] + float(ga) * voxel_;
              pb[x] = origin_[x] + float(gb) * voxel_;
            }
            mesh.vertices.push_back(pa + s * (pb - pa));
          }
          vertex[e] = it->second;
        }
        for (int t = 0; pcl::triTable[cube][t] != -1; t += 3)
          mesh.triangles.emplace_back(vertex[pcl::triTable[cube][t]], vertex[pcl::triTable[cube][t + 1]],
                                      vertex[pcl::triTable[cube][t + 2]]);
      }
  // The tables' winding is one way for every cube: face the normals outward (positive volume).
  double volume = 0;
  for (const auto& t : mesh.triangles)
    volume += double(
        mesh.vertices[std::size_t(t[0])].dot(mesh.vertices[std::size_t(t[1])].cross(mesh.vertices[std::size_t(t[2])])));
  if (volume < 0)
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  return mesh;
}

double rotationAngle(const Eigen::Matrix3d& R) { return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0)); }

// The joint registration's unknowns: per cloud a correction of its prior by the error the
// executor's model draws, a position offset t and a yaw about the prior camera position e:
// C(p) = Rz(yaw) (p - e) + e + t. Roll and pitch are not estimated: the UAV's attitude sensors
// observe them and the positioning error model draws none. `x`'s yaw comes as its cosine and
// sine, computed once for every point one correction moves (per point, they were 1.4 % of a
// thesis mission).
struct Yaw {
  explicit Yaw(const double* x) : c(std::cos(x[3])), s(std::sin(x[3])) {}
  double c, s;
};
Eigen::Vector3d corrected(const double* x, const Yaw& yaw, const Eigen::Vector3d& eye, const Eigen::Vector3d& p) {
  const double dx = p.x() - eye.x(), dy = p.y() - eye.y();
  return {yaw.c * dx - yaw.s * dy + eye.x() + x[0], yaw.s * dx + yaw.c * dy + eye.y() + x[1], p.z() + x[2]};
}

Eigen::Matrix4d correctionMatrix(const double* x, const Eigen::Vector3d& eye) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 3>(0, 0) = Eigen::AngleAxisd(x[3], Eigen::Vector3d::UnitZ()).toRotationMatrix();
  m.block<3, 1>(0, 3) = eye + Eigen::Vector3d(x[0], x[1], x[2]) - m.block<3, 3>(0, 0) * eye;
  return m;
}

// A correction is linear in u = (t, cos yaw, sin yaw): C(p) = J(p) u + k(p).
Eigen::Matrix<double, 3, 5> correctionJacobian(const Eigen::Vector3d& p, const Eigen::Vector3d& eye) {
  const double dx = p.x() - eye.x(), dy = p.y() - eye.y();
  Eigen::Matrix<double, 3, 5> J;
  J << 1, 0, 0, dx, -dy, 0, 1, 0, dy, dx, 0, 0, 1, 0, 0;
  return J;
}

// All matches of a pair of clouds: the sum over them of |W (C_a(p) - C_b(q))|^2 (W^T W the
// inverse of the two surface patches' covariances: GICP's distance) is, for fixed matches, a
// quadratic form z^T H z in z = (u_a, u_b, 1). The pair is one residual block, R z with
// R^T R = H, however many points it matched.
struct PairCost {
  Eigen::Matrix<double, 11, 11> R;
  template <class T>
  bool operator()(const T* xa, const T* xb, T* r) const {
    using std::cos, std::sin;
    const T z[11] = {xa[0], xa[1], xa[2], cos(xa[3]), sin(xa[3]), xb[0], xb[1], xb[2], cos(xb[3]), sin(xb[3]), T(1)};
    for (int i = 0; i < 11; ++i) {
      r[i] = T(0);
      for (int j = 0; j < 11; ++j) r[i] += R(i, j) * z[j];
    }
    return true;
  }
};

// The pose prior: the correction is drawn from the executor's error model.
struct PriorCost {
  double inv_sigma_m, inv_sigma_rad;
  template <class T>
  bool operator()(const T* x, T* r) const {
    for (int k = 0; k < 3; ++k) r[k] = x[k] * inv_sigma_m;
    r[3] = x[3] * inv_sigma_rad;
    return true;
  }
};

// The rigid transform that puts the registered model (rigid in the first cloud's frame) back
// into the world: its rotation is the chordal mean of the priors' orientations against the
// refined ones, its translation the mean offset of the positions after that rotation. Rotating
// by the positions instead (Umeyama) turns 3 cm position noise over a baseline of a metre or
// less into degrees of rotation error (measured: 0.99 deg priors -> 2.4 deg on the cage's cereal
// box under GPS-like noise), while the orientation priors' errors average out over the clouds.
Eigen::Matrix4d alignToPriors(const std::vector<Pose>& refined, const std::vector<const Capture*>& captures) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  const std::size_t n = refined.size();
  if (n == 0) return T;
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < n; ++k)
    sum += captures[k]->T_world_camera_estimated.linear() * refined[k].linear().transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d R = svd.matrixU() * svd.matrixV().transpose();
  if (R.determinant() < 0) {
    Eigen::Matrix3d U = svd.matrixU();
    U.col(2) = -U.col(2);
    R = U * svd.matrixV().transpose();
  }
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k)
    t += captures[k]->T_world_camera_estimated.translation() - R * refined[k].translation();
  T.block<3, 3>(0, 0) = R;
  T.block<3, 1>(0, 3) = t / double(n);
  return T;
}
}  // namespace

class PoseIcp : public Modeler {
 public:
  static void declareParameters(ParamBinder<PoseIcp>& p) {
    p.add("method", &PoseIcp::method_,
          "refinement: icp (point-to-point), gicp (generalized), none (pose prior only); icp and gicp differ only "
          "under registration: sequential")
        .oneOf({"icp", "gicp", "none"});
    p.add("registration", &PoseIcp::registration_,
          "sequential: each cloud refined against the model so far (method), gated by the priors; joint: all "
          "clouds' positions and yaws at once from every overlapping pair's GICP matches and the pose priors")
        .oneOf({"sequential", "joint"});
    p.add("point_sigma_m", &PoseIcp::point_sigma_,
          "joint: a matched point's spread across its surface (depth noise and voxels)")
        .range(1e-5, 1)
        .withUnit("m");
    p.add("pair_points", &PoseIcp::pair_points_,
          "joint: about this many matches a pair of clouds contributes (neighbouring points' errors are correlated: "
          "more would overstate the evidence)")
        .range(10, 100000);
    p.add("joint_rounds", &PoseIcp::joint_rounds_, "joint: rounds of matching and solving").range(1, 1000);
    p.add("environment_anchor", &PoseIcp::anchor_,
          "joint: where the mission knows its environment (map.prior: environment), match each cloud's points "
          "beyond the object to those surfaces too: they put the model where the environment is, not where the "
          "priors average");
    p.add("environment_margin_m", &PoseIcp::env_margin_,
          "joint: the cloud points and known surfaces an anchor matches lie within the target volume grown by this")
        .range(0, 10)
        .withUnit("m");
    p.add("use_help_clouds", &PoseIcp::use_help_, "register and fuse the help clouds too (more overlap between views)");
    p.add("crop_margin_m", &PoseIcp::margin_, "clouds are cropped to the target volume grown by this")
        .range(0, 10)
        .withUnit("m");
    p.add("registration_voxel_m", &PoseIcp::reg_voxel_, "voxel size of the clouds ICP aligns")
        .range(1e-4, 1)
        .withUnit("m");
    p.add("max_correspondence_m", &PoseIcp::max_corr_,
          "sequential: ICP's correspondence distance; joint: the first round's match distance at least")
        .range(1e-4, 10)
        .withUnit("m");
    p.add("max_iterations", &PoseIcp::max_iter_, "sequential: ICP iterations per cloud").range(1, 10000);
    p.add("max_correction_m", &PoseIcp::max_corr_m_,
          "a correction moving the cloud further than this is rejected (prior kept)")
        .range(0, 10)
        .withUnit("m");
    p.add("max_correction_deg", &PoseIcp::max_corr_deg_,
          "a correction rotating the cloud more than this is rejected (prior kept)")
        .range(0, 180)
        .withUnit("deg");
    p.add("gate_sigmas", &PoseIcp::gate_sigmas_,
          "a correction larger than this many standard deviations of the executor's pose error model (sequential: "
          "of two priors' difference; joint: of one prior, once settled) is rejected; 0: only the max_correction "
          "limits")
        .range(0, 100);
    p.add("icp_sigma_deg", &PoseIcp::icp_sigma_deg_,
          "sequential: standard deviation of a correction's own rotation error: its angle is weighted against "
          "the priors' yaw spread (0: applied in full)")
        .range(0, 90)
        .withUnit("deg");
    p.add("model_voxel_m", &PoseIcp::model_voxel_, "voxel size of the fused model").range(1e-4, 1).withUnit("m");
    p.add("outlier_neighbours", &PoseIcp::outlier_k_, "statistical outlier removal: neighbours (0 disables)")
        .range(0, 1000);
    p.add("outlier_stddev", &PoseIcp::outlier_std_, "statistical outlier removal: std-dev multiplier").range(0.1, 100);
    p.add("mesh", &PoseIcp::mesh_,
          "surface model written beside the cloud as model_mesh.ply: tsdf (a signed distance field fused from the "
          "registered clouds and their cameras, marching cubes; closed), none")
        .oneOf({"tsdf", "none"});
    p.add("mesh_voxel_m", &PoseIcp::mesh_voxel_, "voxel size of the signed distance field")
        .range(5e-4, 0.1)
        .withUnit("m");
    p.add("mesh_truncation_voxels", &PoseIcp::mesh_trunc_,
          "the field is truncated this many voxels in front of and behind a point")
        .range(1, 20);
  }

  void configure(const PlanningContext& ctx) override {
    ctx_ = &ctx;
    max_corr_rad_ = max_corr_deg_ * M_PI / 180.0;
  }

  // Two estimates of the same rotation correction: the priors say none (with their yaw
  // difference's spread), ICP says `d`'s (with its own). Their information-weighted mean scales
  // the angle by w = s_prior^2 / (s_prior^2 + s_icp^2): near 1 under GPS-like noise, a third
  // under motion capture, where the priors are about as good as ICP. (Weighting the translation
  // the same way was tried and measured no better: docs/reproduction.md.)
  // The angle is scaled about the cloud's centroid `c`, which keeps where ICP moved the cloud.
  Eigen::Matrix4d blended(const Eigen::Matrix4d& d, const Eigen::Vector3d& c) const {
    const PoseErrorModel& e = ctx_->poseErrorModel();
    const double s_icp = icp_sigma_deg_ * M_PI / 180.0;
    if (e.yaw_sigma_rad <= 0 || s_icp <= 0) return d;  // unknown model: ICP alone
    const double prior_var = 2 * e.yaw_sigma_rad * e.yaw_sigma_rad;
    const double w = prior_var / (prior_var + s_icp * s_icp);
    const Eigen::AngleAxisd aa(Eigen::Matrix3d(d.block<3, 3>(0, 0)));
    const Eigen::Matrix3d R = Eigen::AngleAxisd(w * aa.angle(), aa.axis()).toRotationMatrix();
    Eigen::Matrix4d out = Eigen::Matrix4d::Identity();
    out.block<3, 3>(0, 0) = R;
    out.block<3, 1>(0, 3) = d.block<3, 3>(0, 0) * c + d.block<3, 1>(0, 3) - R * c;
    return out;
  }

  // The largest correction the priors can justify. A cloud is corrected against the model built
  // from earlier clouds, so the correction estimates the difference of two priors' errors: per
  // axis sigma * sqrt(2), over three axes sqrt(6) sigma for the translation; the yaw is the only
  // rotation the error model draws. Larger corrections come from ICP sliding on the shape, not
  // from the poses (measured under motion capture: 1.6 mm priors corrected to 20 mm errors).
  void correctionLimits(double& max_m, double& max_rad) const {
    max_m = max_corr_m_;
    max_rad = max_corr_rad_;
    const PoseErrorModel& e = ctx_->poseErrorModel();
    if (gate_sigmas_ <= 0 || (e.position_sigma_m <= 0 && e.yaw_sigma_rad <= 0)) return;  // unknown model
    max_m = std::min(max_m, gate_sigmas_ * std::sqrt(6.0) * e.position_sigma_m);
    max_rad = std::min(max_rad, gate_sigmas_ * std::sqrt(2.0) * e.yaw_sigma_rad);
  }

  ModelResult build(const std::vector<Capture>& captures, const std::string& out_dir) override {
    ModelResult res;
    // Each part's wall time, on the debug log: where a model's seconds go.
    auto mark = std::chrono::steady_clock::now();
    const auto lap = [&mark](const char* part) {
      const auto now = std::chrono::steady_clock::now();
      spdlog::debug("pose_icp: {} {:.3f} s", part, std::chrono::duration<double>(now - mark).count());
      mark = now;
    };
    Box3d region = ctx_->target().box();
    region.extend(region.min() - Eigen::Vector3d::Constant(margin_));
    region.extend(region.max() + Eigen::Vector3d::Constant(margin_));
    // Each cloud placed by its prior and cropped; the registration finds a correction of each
    // (applied to these points) and one transform of the whole model into the world.
    std::vector<const Capture*> used;
    std::vector<Cloud::Ptr> clouds, anchors;
    const bool joint = registration_ == "joint" && method_ != "none";
    const bool anchored = joint && anchor_ && ctx_->environment();
    const FloatBox keep(region), near_environment(anchorRegion());
    const ObjectBounds object = objectBounds();
    // Each capture's kept points gather in these, then move to clouds of their exact size. Room
    // for every point in each cloud cost more than the copy: the untouched room shares the huge
    // pages (2 MiB) the kept points touch, and the kernel zeroes each whole (3 % of a cage
    // mission); growing by doubling copied each cloud about twice.
    std::vector<pcl::PointXYZ, Eigen::aligned_allocator<pcl::PointXYZ>> kept, near;
    const auto exact = [](const std::vector<pcl::PointXYZ, Eigen::aligned_allocator<pcl::PointXYZ>>& points) {
      Cloud::Ptr cloud(new Cloud);
      cloud->points.assign(points.begin(), points.end());
      cloud->width = std::uint32_t(points.size());
      cloud->height = 1;
      return cloud;
    };
    for (std::size_t i = 0; i < captures.size(); ++i) {
      const Capture& c = captures[i];
      if (c.kind == CaptureKind::Help && !use_help_) continue;
      used.push_back(&c);
      // Placed by the prior and cropped in one pass: the whole placed cloud was a copy of every
      // point of every capture.
      const Eigen::Matrix4f T = c.T_world_camera_estimated.matrix().cast<float>();
      kept.clear();
      near.clear();
      kept.reserve(c.points_camera.size());
      if (anchored) near.reserve(c.points_camera.size());
      for (const auto& p : c.points_camera) {
        const Eigen::Vector4f q = T * Eigen::Vector4f(p.x(), p.y(), p.z(), 1.f);
        const pcl::PointXYZ w(q.x(), q.y(), q.z());
        if (keep.contains(w)) kept.push_back(w);
        if (anchored && near_environment.contains(w) && object.outside(w)) near.push_back(w);
      }
      clouds.push_back(exact(kept));
      if (anchored) anchors.push_back(exact(near));
      CloudRegistration reg;
      reg.index = int(i);
      reg.kind = c.kind;
      res.registrations.push_back(reg);
    }
    std::vector<Eigen::Matrix4f> corrections(used.size(), Eigen::Matrix4f::Identity());
    Eigen::Matrix4d align = Eigen::Matrix4d::Identity();
    if (joint)
      registerJointly(clouds, anchors, used, corrections, res.registrations);
    else
      align = registerSequentially(clouds, used, corrections, res.registrations);
    lap("registration");
    Cloud::Ptr model(new Cloud);
    for (std::size_t k = 0; k < used.size(); ++k) {
      res.registrations[k].T_world_camera_refined =
          Pose(Eigen::Matrix4d(align * refinedPose(corrections[k], *used[k]).matrix()));
      Cloud moved;
      pcl::transformPointCloud(*clouds[k], moved, corrections[k]);
      *model += moved;
    }
    if (model->empty()) {
      res.status = ModelStatus::Failed;
      res.message = "no captured point lies near the target";
      return res;
    }
    Cloud::Ptr aligned_model(new Cloud);
    pcl::transformPointCloud(*model, *aligned_model, Eigen::Matrix4f(align.cast<float>()));
    Cloud::Ptr fused = crop(voxel(aligned_model, model_voxel_), ctx_->target().box());
    if (outlier_k_ > 0 && int(fused->size()) > outlier_k_) {
      fused = removeOutliers(fused, outlier_k_, outlier_std_, ctx_->threads());
    }
    res.points_world.reserve(fused->size());
    for (const auto& p : *fused) res.points_world.emplace_back(p.x, p.y, p.z);
    lap("fusion");
    if (mesh_ != "none") {
      // Whole clouds, not cropped: a ray to the floor beyond the box carves the free space it
      // crosses inside it. Every second point: a millimetre or two apart at these ranges, below
      // the field's voxel (every fourth lowered the cage cereal box's mesh F-score at 5 mm under
      // motion capture from 0.978 to 0.955, every eighth to 0.53: too few rays carve its shadow).
      // The clouds are split over the threads, each into its own volume, merged exactly.
      // A large target volume (a facade) at 3 mm would be billions of cells: the voxel grows
      // until one volume fits kMaxMeshCells, and fewer threads fuse when their copies would not.
      const Box3d box = ctx_->target().box();
      double voxel_m = mesh_voxel_;
      if (const double cells = box.volume() / std::pow(mesh_voxel_, 3); cells > kMaxMeshCells) {
        voxel_m = mesh_voxel_ * std::cbrt(cells / kMaxMeshCells);
        spdlog::warn("pose_icp: the target volume at mesh_voxel_m = {} m would be {:.3g} cells; the mesh uses {:.4f} m",
                     mesh_voxel_, cells, voxel_m);
      }
      const TsdfVolume empty(box, voxel_m, mesh_trunc_ * voxel_m);
      const int copies = std::max(1, int(2 * kMaxMeshCells / std::max(1.0, double(empty.cells()))));
      std::vector<TsdfVolume> parts(std::size_t(std::clamp(std::min(ctx_->threads(), copies), 1, int(used.size()))),
                                    empty);
      parallelFor(parts.size(), ctx_->threads(), [&](std::size_t begin, std::size_t end) {
        for (std::size_t part = begin; part < end; ++part)
          for (std::size_t k = part; k < used.size(); k += parts.size()) {
            const Pose& T = res.registrations[k].T_world_camera_refined;
            const Eigen::Matrix3f R = T.linear().cast<float>();
            const Eigen::Vector3f t = T.translation().cast<float>();
            Cloud rays;
            const auto& pts = used[k]->points_camera;
            for (std::size_t i = 0; i < pts.size(); i += 2) {
              const Eigen::Vector3f w = R * pts[i] + t;
              rays.push_back(pcl::PointXYZ(w.x(), w.y(), w.z()));
            }
            parts[part].integrate(rays, t);
          }
      });
      for (std::size_t part = 1; part < parts.size(); ++part) parts[0].merge(parts[part]);
      lap("mesh volume");
      res.mesh = parts[0].extract();
      lap("marching cubes");
    }
    if (!out_dir.empty()) {
      writePly(out_dir + "/model.ply", res.points_world);
      res.model_file = "model.ply";
      if (!res.mesh.triangles.empty()) {
        writeMeshPly(out_dir + "/model_mesh.ply", res.mesh.vertices, res.mesh.triangles);
        res.mesh_file = "model_mesh.ply";
      }
      lap("writing");
    }
    return res;
  }

  // A cloud's points as the joint registration matches them: a tree, GICP's covariances and
  // normals (the covariances' flat direction, facing `eye`, unless given), and their bounds.
  // Covariances and normals are computed where a match needs them (prepare()): the matching
  // visits a few hundred points of a source and reaches a fraction of a target, and computing
  // every point's (a 20-neighbour search each) was a third of a cage mission.
  struct Surface {
    Cloud::Ptr points;                      // placed by the prior; the tree is never rebuilt
    std::shared_ptr<NanoflannSearch> tree;  // over the points (only_matched: those they were kept from)
    Gicp::MatricesVectorPtr cov;            // where ready
    std::vector<Eigen::Vector3f> normals;   // where ready, or given for all
    std::vector<char> ready;
    bool given_normals = false;
    Eigen::Vector3d eye = Eigen::Vector3d::Zero();
    Eigen::Vector3f lo = Eigen::Vector3f::Zero(), hi = Eigen::Vector3f::Zero();
  };
  // `only_matched`: the points are only ever matched from, never to: only those the matching
  // visits (about 2 pair_points, evenly spread) are kept, their covariances from all.
  Surface surfaceOf(Cloud::Ptr points, const Eigen::Vector3d& eye, std::vector<Eigen::Vector3f> normals = {},
                    bool only_matched = false) const {
    Surface s;
    s.points = std::move(points);
    if (s.points->size() < std::size_t(kMinPairMatches)) return s;  // too few to match
    s.tree = std::make_shared<NanoflannSearch>();
    s.tree->setInputCloud(s.points);
    if (only_matched) {
      const std::size_t stride = std::max<std::size_t>(1, s.points->size() / std::size_t(2 * pair_points_));
      Cloud::Ptr kept(new Cloud);
      for (std::size_t k = 0; k < s.points->size(); k += stride) kept->push_back((*s.points)[k]);
      s.points = kept;
    }
    s.eye = eye;
    s.cov = std::make_shared<Gicp::MatricesVector>(s.points->size());
    s.ready.assign(s.points->size(), 0);
    s.given_normals = !normals.empty();
    s.normals = std::move(normals);
    if (!s.given_normals) s.normals.resize(s.points->size());
    s.lo = s.hi = (*s.points)[0].getVector3fMap();
    for (const auto& p : *s.points) {
      s.lo = s.lo.cwiseMin(p.getVector3fMap());
      s.hi = s.hi.cwiseMax(p.getVector3fMap());
    }
    return s;
  }
  std::size_t sourceStride(const Surface& s) const {
    return std::max<std::size_t>(1, s.points->size() / std::size_t(2 * pair_points_));
  }
  // Computes the covariance and normal of each listed point of each surface not yet ready, all
  // on the threads at once (each point's own arithmetic, so the same at any thread count).
  void prepare(const std::vector<std::pair<Surface*, std::vector<std::size_t>>>& work) const {
    std::vector<std::pair<Surface*, std::size_t>> todo;
    for (const auto& [s, list] : work)
      for (std::size_t k : list)
        if (!s->ready[k]) todo.emplace_back(s, k);
    // Once each (several pairs match into one surface): no two threads write one point.
    std::sort(todo.begin(), todo.end());
    todo.erase(std::unique(todo.begin(), todo.end()), todo.end());
    parallelFor(todo.size(), ctx_->threads(), [&](std::size_t begin, std::size_t end) {
      pcl::Indices nn;
      std::vector<float> d2;
      for (std::size_t i = begin; i < end; ++i) {
        Surface& s = *todo[i].first;
        const std::size_t k = todo[i].second;
        Eigen::Matrix3d& c = (*s.cov)[k];
        c = gicpCovariance((*s.points)[k], *s.tree, kGicpNeighbours, kGicpEpsilon, nn, d2);
        if (!s.given_normals) {
          const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(c);
          Eigen::Vector3f nk = es.eigenvectors().col(0).cast<float>();
          if (nk.dot(s.eye.cast<float>() - (*s.points)[k].getVector3fMap()) < 0) nk = -nk;
          s.normals[k] = nk;
        }
      }
    });
    for (const auto& [s, k] : todo) s->ready[k] = 1;
  }

  // The known environment's surfaces inside `region`, sampled on a grid of `spacing` over each
  // triangle, with the triangles' outward normals (a wall's far face then faces away from every
  // camera inside, and no cloud point matches it). Only the part of a triangle over the region is
  // visited, and the spacing doubles until the samples fit kMaxKnownPoints (a site's ground).
  static Cloud::Ptr sampleKnown(const sim::Mesh& mesh, const Box3d& region, double spacing,
                                std::vector<Eigen::Vector3f>& normals) {
    for (;; spacing *= 2) {
      Cloud::Ptr out(new Cloud);
      normals.clear();
      bool fits = true;
      for (std::size_t k = 0; k < mesh.triangles.size() && fits; ++k) {
        const Eigen::Vector3i& t = mesh.triangles[k];
        const Eigen::Vector3d a = mesh.vertices[std::size_t(t[0])].cast<double>();
        const Eigen::Vector3d ab = mesh.vertices[std::size_t(t[1])].cast<double>() - a;
        const Eigen::Vector3d ac = mesh.vertices[std::size_t(t[2])].cast<double>() - a;
        const Eigen::Vector3d n = ab.cross(ac);
        if (n.norm() <= 0) continue;
        const Eigen::Vector3f normal = n.normalized().cast<float>();
        Box3d bounds(a, a);
        bounds.extend(a + ab);
        bounds.extend(a + ac);
        if (!bounds.intersects(region)) continue;
        // The region's part of the triangle's plane lies within its corners' projections (u, v).
        Eigen::Matrix2d gram;
        gram << ab.dot(ab), ab.dot(ac), ab.dot(ac), ac.dot(ac);
        const Eigen::Matrix2d to_uv = gram.inverse();
        Eigen::Vector2d lo(1, 1), hi(0, 0);
        for (int c = 0; c < 8; ++c) {
          const Eigen::Vector3d d = region.corner(Box3d::CornerType(c)) - a;
          const Eigen::Vector2d uv = to_uv * Eigen::Vector2d(d.dot(ab), d.dot(ac));
          lo = lo.cwiseMin(uv);
          hi = hi.cwiseMax(uv);
        }
        const auto nu = std::int64_t(std::ceil(ab.norm() / spacing)), nv = std::int64_t(std::ceil(ac.norm() / spacing));
        const auto first = [](double f, std::int64_t n) {
          return std::clamp(std::int64_t(std::floor(f * n)), std::int64_t(0), n);
        };
        const auto last = [](double f, std::int64_t n) {
          return std::clamp(std::int64_t(std::ceil(f * n)), std::int64_t(0), n);
        };
        for (std::int64_t i = first(lo.x(), nu); i <= last(hi.x(), nu) && fits; ++i)
          for (std::int64_t j = first(lo.y(), nv); j <= last(hi.y(), nv) && j * nu <= (nu - i) * nv; ++j) {
            const Eigen::Vector3d p = a + (double(i) / double(nu)) * ab + (double(j) / double(nv)) * ac;
            if (!region.contains(p)) continue;
            out->push_back(pcl::PointXYZ(float(p.x()), float(p.y()), float(p.z())));
            normals.push_back(normal);
            if (out->size() > kMaxKnownPoints) {
              fits = false;
              break;
            }
          }
      }
      if (fits) return out;
      spdlog::warn(
          "pose_icp: the known environment near the target at {:.4f} m spacing is over {} points; sampled "
          "more coarsely",
          spacing, kMaxKnownPoints);
    }
  }

  // All clouds registered at once: every pair that overlaps contributes point-to-point matches
  // with GICP's covariances, every cloud its pose prior, and Ceres finds the position-and-yaw
  // corrections that explain both (a pose graph whose edges are the matched points themselves,
  // so a pair constrains only what its surfaces can observe: a plane does not pin the slide
  // along it). The matches are found again from the corrected clouds each round, as ICP does.
  // Where the mission knows its environment, each cloud's points beyond the object (`anchors`)
  // are also matched to those surfaces, which do not move: they put the model where the
  // environment is. Without them the priors fix where it lies, averaged over every cloud.
  void registerJointly(const std::vector<Cloud::Ptr>& clouds, const std::vector<Cloud::Ptr>& anchors,
                       const std::vector<const Capture*>& used, std::vector<Eigen::Matrix4f>& corrections,
                       std::vector<CloudRegistration>& regs) const {
    struct Node {
      Surface own;     // on registration voxels, cropped to the target
      Surface anchor;  // beyond the object, matched to the known environment
      Eigen::Vector3d eye = Eigen::Vector3d::Zero();
      double x[4] = {0, 0, 0, 0};
      bool linked = false;    // matched to another cloud or the environment in the last round
      bool rejected = false;  // its correction failed the gate: the prior stands
    };
    struct Pair {
      std::size_t a, b;
      bool anchor;  // a's anchor points against the environment (b), else a's against b's
    };
    const std::size_t n = clouds.size();
    if (n == 0) return;
    // The error model's spreads (a part it calls exact held nearly fixed). Where the executor
    // reports none, GPS-like spreads: without priors a symmetric object's free motions (a
    // cylinder's turn about its axis) would drift unchecked.
    const PoseErrorModel& e = ctx_->poseErrorModel();
    const bool known = e.position_sigma_m > 0 || e.yaw_sigma_rad > 0;
    const PoseErrorModel assumed = known ? e : positioningPreset("gps");
    const double sigma_m = std::max(assumed.position_sigma_m, 1e-6);
    const double sigma_rad = std::max(assumed.yaw_sigma_rad, 1e-6);
    const double first_reach = std::max(max_corr_, 2 * std::sqrt(6.0) * assumed.position_sigma_m);
    // Node n, when present, is the environment: fixed, its points in the world frame.
    std::vector<Node> nodes(n);
    for (std::size_t i = 0; i < n; ++i) {
      Node& c = nodes[i];
      c.eye = used[i]->T_world_camera_estimated.translation();
      c.own = surfaceOf(voxel(clouds[i], reg_voxel_), c.eye);
      if (!anchors.empty()) c.anchor = surfaceOf(voxel(anchors[i], reg_voxel_), c.eye, {}, true);
    }
    if (!anchors.empty()) {
      Box3d region = anchorRegion();
      region.extend(region.min() - Eigen::Vector3d::Constant(first_reach));
      region.extend(region.max() + Eigen::Vector3d::Constant(first_reach));
      std::vector<Eigen::Vector3f> normals;
      Cloud::Ptr known_points = sampleKnown(*ctx_->environment(), region, reg_voxel_, normals);
      Node env;
      env.own = surfaceOf(known_points, env.eye, std::move(normals));
      if (env.own.tree) nodes.push_back(std::move(env));
    }
    {  // every point the matching visits as a source (its stride), before the first round
      std::vector<std::pair<Surface*, std::vector<std::size_t>>> sources;
      for (Node& c : nodes)
        for (Surface* s : {&c.own, &c.anchor})
          if (s->tree) {
            sources.emplace_back(s, std::vector<std::size_t>());
            for (std::size_t k = 0; k < s->points->size(); k += sourceStride(*s)) sources.back().second.push_back(k);
          }
      prepare(sources);
    }
    // GICP's covariances are unit-scaled with epsilon across the surface: scaled so that the
    // spread across the surface is the points' own (point_sigma_m), along it sqrt(1/epsilon) times.
    const double cov_scale = point_sigma_ * point_sigma_ / kGicpEpsilon;
    const float reach = float(max_corr_ + 6 * sigma_m);  // bounds grown by what two priors can be off
    const auto overlaps = [reach](const Surface& s, const Surface& t) {
      return s.tree && t.tree && ((s.lo.array() - reach) <= t.hi.array()).all() &&
             ((t.lo.array() - reach) <= s.hi.array()).all();
    };
    // The largest correction of one prior the error model allows (gate_sigmas; over three axes
    // sqrt(3) sigma), within max_correction_m / _deg.
    double gate_m = max_corr_m_, gate_rad = max_corr_rad_;
    if (gate_sigmas_ > 0 && assumed.position_sigma_m > 0)
      gate_m = std::min(gate_m, gate_sigmas_ * std::sqrt(3.0) * sigma_m);
    if (gate_sigmas_ > 0 && assumed.yaw_sigma_rad > 0) gate_rad = std::min(gate_rad, gate_sigmas_ * sigma_rad);
    std::vector<Pair> pairs;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        if (overlaps(nodes[i].own, nodes[j].own)) pairs.push_back({i, j, false});
    const std::size_t env_pairs_from = pairs.size();
    if (nodes.size() > n)
      for (std::size_t i = 0; i < n; ++i)
        if (overlaps(nodes[i].anchor, nodes[n].own)) pairs.push_back({i, n, true});
    const auto source = [&](const Pair& p) -> const Surface& { return p.anchor ? nodes[p.a].anchor : nodes[p.a].own; };
    struct Match {
      int a, b;
    };
    Progress progress("pose_icp: registering clouds jointly", std::size_t(joint_rounds_));
    int last = joint_rounds_;
    for (int round = 0; round < last; ++round) {
      // Coarse to fine: at first matches as far apart as two priors' errors can put them (twice
      // their difference's spread on each axis), or max_correspondence_m; two voxels at the end.
      const double reach_m = std::max(first_reach * std::pow(0.8, round), 2.0 * reg_voxel_);
      // Matches of every pair at the current corrections (on the threads, each pair its own list):
      // the nearest point within reach, then (once the targets' normals are ready) only where
      // both face the same way.
      std::vector<std::vector<Match>> matches(pairs.size());
      parallelFor(pairs.size(), ctx_->threads(), [&](std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) {
          const Node& a = nodes[pairs[k].a];
          const Node& b = nodes[pairs[k].b];
          const Surface& sa = source(pairs[k]);
          const Surface& sb = b.own;
          if (a.rejected || b.rejected) continue;
          const std::size_t stride = sourceStride(sa);
          const Eigen::Matrix3d Rb_inv = Eigen::AngleAxisd(-b.x[3], Eigen::Vector3d::UnitZ()).toRotationMatrix();
          const Eigen::Vector3d tb(b.x[0], b.x[1], b.x[2]);
          const Yaw yaw_a(a.x);
          int last = -1;  // the point the previous search found: neighbouring queries find near ones
          for (std::size_t ia = 0; ia < sa.points->size(); ia += stride) {
            const Eigen::Vector3d w = corrected(a.x, yaw_a, a.eye, (*sa.points)[ia].getVector3fMap().cast<double>());
            const Eigen::Vector3f in_b = (Rb_inv * (w - b.eye - tb) + b.eye).cast<float>();
            // The nearest point is no farther than the last one found: a first bound that cuts much
            // of the search (grown by 1e-5 over the rounding of the distance; any bound at or above
            // the nearest distance finds the same point).
            double bound = reach_m * reach_m;
            if (last >= 0)
              bound = std::min(
                  bound, 1.00001 * double((sb.points->at(std::size_t(last)).getVector3fMap() - in_b).squaredNorm()));
            int j = 0;
            float dj = 0;
            if (sb.tree->nearestWithin(pcl::PointXYZ(in_b.x(), in_b.y(), in_b.z()), bound, j, dj)) {
              matches[k].push_back({int(ia), j});
              last = j;
            }
          }
        }
      });
      std::vector<std::pair<Surface*, std::vector<std::size_t>>> wanted;
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        if (matches[k].empty()) continue;
        wanted.emplace_back(&nodes[pairs[k].b].own, std::vector<std::size_t>());
        for (const Match& m : matches[k]) wanted.back().second.push_back(std::size_t(m.b));
      }
      prepare(wanted);
      parallelFor(pairs.size(), ctx_->threads(), [&](std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) {
          const Node& a = nodes[pairs[k].a];
          const Node& b = nodes[pairs[k].b];
          const Surface& sa = source(pairs[k]);
          const Surface& sb = b.own;
          const Eigen::Matrix3f Rab =
              Eigen::AngleAxisf(float(a.x[3] - b.x[3]), Eigen::Vector3f::UnitZ()).toRotationMatrix();
          // The same surface seen from both: near, and facing the same way (a thin object's
          // far face lies within reach of its near one, facing away).
          auto& list = matches[k];
          list.erase(std::remove_if(list.begin(), list.end(),
                                    [&](const Match& m) {
                                      return !((Rab * sa.normals[std::size_t(m.a)]).dot(sb.normals[std::size_t(m.b)]) >=
                                               kMinNormalCos);
                                    }),
                     list.end());
          if (list.size() < std::size_t(kMinPairMatches)) list.clear();  // too little overlap
        }
      });
      if (round == 0) {
        // Measured overlap picks the pairs of clouds: each cloud keeps its kPartners best-matched
        // others (views far apart add little that their neighbours do not, and cost as much).
        // Every cloud keeps its match to the environment.
        std::vector<std::vector<std::pair<std::size_t, std::size_t>>> partners(n);  // (matches, pair)
        for (std::size_t k = 0; k < env_pairs_from; ++k)
          if (!matches[k].empty()) {
            partners[pairs[k].a].emplace_back(matches[k].size(), k);
            partners[pairs[k].b].emplace_back(matches[k].size(), k);
          }
        std::vector<char> keep(pairs.size(), 0);
        for (auto& list : partners) {
          std::sort(list.begin(), list.end(), [](const auto& x, const auto& y) {
            return x.first != y.first ? x.first > y.first : x.second < y.second;
          });
          for (std::size_t r = 0; r < std::min<std::size_t>(list.size(), kPartners); ++r) keep[list[r].second] = 1;
        }
        std::vector<Pair> kept_pairs;
        std::vector<std::vector<Match>> kept_matches;
        for (std::size_t k = 0; k < pairs.size(); ++k)
          if (keep[k] || k >= env_pairs_from) {
            kept_pairs.push_back(pairs[k]);
            kept_matches.push_back(std::move(matches[k]));
          }
        pairs.swap(kept_pairs);
        matches.swap(kept_matches);
      }
      ceres::Problem problem;
      for (std::size_t i = 0; i < n; ++i) {
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<PriorCost, 4, 4>(new PriorCost{1.0 / sigma_m, 1.0 / sigma_rad}), nullptr,
            nodes[i].x);
        nodes[i].linked = false;
      }
      std::vector<PairCost*> costs(pairs.size(), nullptr);
      parallelFor(pairs.size(), ctx_->threads(), [&](std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) {
          if (matches[k].empty()) continue;
          const Node& a = nodes[pairs[k].a];
          const Node& b = nodes[pairs[k].b];
          const Surface& sa = source(pairs[k]);
          const Surface& sb = b.own;
          const Eigen::Matrix3d Ra = Eigen::AngleAxisd(a.x[3], Eigen::Vector3d::UnitZ()).toRotationMatrix();
          const Eigen::Matrix3d Rb = Eigen::AngleAxisd(b.x[3], Eigen::Vector3d::UnitZ()).toRotationMatrix();
          const Yaw yaw_a(a.x), yaw_b(b.x);
          Eigen::Matrix<double, 11, 11> H = Eigen::Matrix<double, 11, 11>::Zero();
          for (const Match& m : matches[k]) {
            const Eigen::Vector3d p = (*sa.points)[std::size_t(m.a)].getVector3fMap().cast<double>();
            const Eigen::Vector3d q = (*sb.points)[std::size_t(m.b)].getVector3fMap().cast<double>();
            const Eigen::Matrix3d M = cov_scale * (Ra * (*sa.cov)[std::size_t(m.a)] * Ra.transpose() +
                                                   Rb * (*sb.cov)[std::size_t(m.b)] * Rb.transpose());
            const Eigen::Matrix3d info = M.inverse();
            Eigen::Matrix<double, 3, 11> G;
            G << correctionJacobian(p, a.eye), -correctionJacobian(q, b.eye),
                Eigen::Vector3d(a.eye.x() - b.eye.x(), a.eye.y() - b.eye.y(), p.z() - q.z());
            // Huber's weight at the current corrections (iteratively reweighted least squares).
            const Eigen::Vector3d d = corrected(a.x, yaw_a, a.eye, p) - corrected(b.x, yaw_b, b.eye, q);
            const double r = std::sqrt(d.dot(info * d));
            const double w = r <= kHuberSigmas ? 1.0 : kHuberSigmas / r;
            // 11 x 3 times 3 x 11 coefficient by coefficient: Eigen's general product kernel (its
            // choice above 20 summed dimensions) cost more than the products, for the same sums.
            const Eigen::Matrix<double, 11, 3> T = w * G.transpose() * info;
            H.noalias() += T.lazyProduct(G);
          }
          const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 11, 11>> es(H);
          auto* cost = new PairCost;
          cost->R = es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() * es.eigenvectors().transpose();
          costs[k] = cost;
        }
      });
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        if (!costs[k]) continue;
        Node& a = nodes[pairs[k].a];
        Node& b = nodes[pairs[k].b];
        a.linked = b.linked = true;
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PairCost, 11, 4, 4>(costs[k]), nullptr, a.x, b.x);
      }
      if (nodes.size() > n && problem.HasParameterBlock(nodes[n].x)) problem.SetParameterBlockConstant(nodes[n].x);
      std::vector<double> before;
      for (const Node& c : nodes) before.insert(before.end(), c.x, c.x + 4);
      ceres::Solver::Options so;
      so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;  // a pair touches 8 of the 4n unknowns
      so.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
      so.max_num_iterations = 20;
      so.num_threads = 1;  // Ceres' threads sum the cost in any order: the same numbers need one
      so.logging_type = ceres::SILENT;
      ceres::Solver::Summary summary;
      ceres::Solve(so, &problem, &summary);
      double change = 0;
      for (std::size_t i = 0; i < n; ++i)
        for (int k = 0; k < 4; ++k) change = std::max(change, std::abs(nodes[i].x[k] - before[4 * i + std::size_t(k)]));
      // Once settled, a correction the prior cannot have been wrong by comes from matches on the
      // wrong surface: that cloud keeps its prior and loses its pairs, and the others settle again
      // without it (a few more rounds, once). Early rounds' coarse matches pass through such
      // corrections on their way, so only the settled ones are judged.
      const bool settled = change < kSettled || round + 1 == last;
      bool rejected = false;
      for (std::size_t i = 0; i < n; ++i) {
        Node& c = nodes[i];
        if (settled && !c.rejected && (std::hypot(c.x[0], c.x[1], c.x[2]) > gate_m || std::abs(c.x[3]) > gate_rad)) {
          spdlog::debug("pose_icp: a joint correction beyond the gate ({:.1f} mm, {:.2f} deg): the prior kept",
                        1e3 * std::hypot(c.x[0], c.x[1], c.x[2]), c.x[3] * 180 / M_PI);
          c.rejected = true;
          std::fill(c.x, c.x + 4, 0.0);
          rejected = true;
        }
      }
      if (round < joint_rounds_) progress.advance();
      if (rejected && last == joint_rounds_) last = round + 1 + std::max(3, joint_rounds_ / 2);
      if (settled && !rejected) break;
    }
    for (std::size_t i = 0; i < n; ++i) {
      corrections[i] = correctionMatrix(nodes[i].x, nodes[i].eye).cast<float>();
      regs[i].converged = nodes[i].linked && !nodes[i].rejected;
    }
  }

  // The object's rough bounding cylinder (as the operator gave it) grown by two registration
  // voxels: the points outside are what the known environment may explain.
  struct ObjectBounds {
    double cx, cy, r, z0, z1;
    bool outside(const pcl::PointXYZ& p) const { return p.z < z0 || p.z > z1 || std::hypot(p.x - cx, p.y - cy) > r; }
  };
  ObjectBounds objectBounds() const {
    const TargetObject& o = ctx_->target().object();
    const double clear = 2.0 * reg_voxel_;
    return {o.center_m.x(), o.center_m.y(), o.radius_m + clear, o.center_m.z() - o.height_m / 2 - clear,
            o.center_m.z() + o.height_m / 2 + clear};
  }

  // Where a cloud's points may anchor it to the known environment: the target volume grown by
  // environment_margin_m.
  Box3d anchorRegion() const {
    Box3d region = ctx_->target().box();
    region.extend(region.min() - Eigen::Vector3d::Constant(env_margin_));
    region.extend(region.max() + Eigen::Vector3d::Constant(env_margin_));
    return region;
  }

  // The correction of a cloud's points applied to its camera.
  static Pose refinedPose(const Eigen::Matrix4f& correction, const Capture& c) {
    return Pose(Eigen::Matrix4d(correction.cast<double>() * c.T_world_camera_estimated.matrix()));
  }

  // The first cloud starts the model; every later one is registered to the model so far. The
  // model is then rigidly consistent, in the frame of the first cloud's pose; a final
  // least-squares alignment of all refined poses to all pose priors (returned) puts it back into
  // the world frame, with the priors' errors averaged out instead of the first one inherited.
  Eigen::Matrix4d registerSequentially(const std::vector<Cloud::Ptr>& clouds, const std::vector<const Capture*>& used,
                                       std::vector<Eigen::Matrix4f>& corrections,
                                       std::vector<CloudRegistration>& regs) const {
    Cloud::Ptr model_ds(new Cloud);
    std::vector<Pose> refined_poses;
    double gate_m = 0, gate_rad = 0;
    correctionLimits(gate_m, gate_rad);
    Progress progress("pose_icp: registering clouds", clouds.size());
    for (std::size_t i = 0; i < clouds.size(); ++i) {
      const bool anchored = i > 0;
      Cloud::Ptr ds = voxel(clouds[i], reg_voxel_);
      Eigen::Matrix4f correction = Eigen::Matrix4f::Identity();
      bool converged = !anchored;
      if (anchored && method_ != "none" && ds->size() >= 30 && model_ds->size() >= 30) {
        Cloud aligned;
        if (method_ == "gicp") {
          Gicp icp;
          setup(icp, ds, model_ds);
          // Both trees and covariances built here (on the threads); PCL would build them again.
          auto source_tree = std::make_shared<NanoflannSearch>(), target_tree = std::make_shared<NanoflannSearch>();
          source_tree->setInputCloud(ds);
          target_tree->setInputCloud(model_ds);
          icp.setSearchMethodSource(source_tree, true);
          icp.setSearchMethodTarget(target_tree, true);
          const int k = icp.getCorrespondenceRandomness();
          icp.setSourceCovariances(gicpCovariances(*ds, *source_tree, k, kGicpEpsilon, ctx_->threads()));
          icp.setTargetCovariances(gicpCovariances(*model_ds, *target_tree, k, kGicpEpsilon, ctx_->threads()));
          icp.align(aligned);
          converged = icp.hasConverged();
          if (converged) correction = icp.getFinalTransformation();
        } else {
          pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
          setup(icp, ds, model_ds);
          icp.align(aligned);
          converged = icp.hasConverged();
          if (converged) correction = icp.getFinalTransformation();
        }
      }
      // ICP on near-symmetric objects can slide or spin into a wrong minimum: a correction larger
      // than the pose priors can be wrong by is rejected and the prior kept.
      if (converged && anchored) {
        const Eigen::Matrix4d d = correction.cast<double>();
        if (d.block<3, 1>(0, 3).norm() > gate_m || rotationAngle(d.block<3, 3>(0, 0)) > gate_rad) {
          correction.setIdentity();
          converged = false;
        } else {
          Eigen::Vector4f centroid;
          pcl::compute3DCentroid(*ds, centroid);
          correction = blended(d, centroid.head<3>().cast<double>()).cast<float>();
        }
      }
      corrections[i] = correction;
      regs[i].converged = converged;
      refined_poses.push_back(refinedPose(correction, *used[i]));
      Cloud::Ptr moved_ds(new Cloud);
      pcl::transformPointCloud(*ds, *moved_ds, correction);
      *model_ds += *moved_ds;
      model_ds = voxel(model_ds, reg_voxel_);
      progress.advance();
    }
    return used.empty() ? Eigen::Matrix4d::Identity() : alignToPriors(refined_poses, used);
  }

 private:
  template <class Icp>
  void setup(Icp& icp, const Cloud::Ptr& source, const Cloud::Ptr& target) const {
    icp.setInputSource(source);
    icp.setInputTarget(target);
    icp.setSearchMethodSource(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new NanoflannSearch));
    icp.setSearchMethodTarget(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new NanoflannSearch));
    icp.setMaxCorrespondenceDistance(max_corr_);
    icp.setMaximumIterations(max_iter_);
    icp.setTransformationEpsilon(1e-8);
    icp.setEuclideanFitnessEpsilon(1e-8);
  }

  const PlanningContext* ctx_ = nullptr;
  double max_corr_deg_ = 10.0;
  std::string method_ = "gicp";
  bool use_help_ = true;
  double margin_ = 0.1, max_corr_ = 0.05, outlier_std_ = 2.0;
  float reg_voxel_ = 0.005f, model_voxel_ = 0.003f;
  int max_iter_ = 60, outlier_k_ = 16;
  double max_corr_m_ = 0.15, max_corr_rad_ = 0.17;
  double gate_sigmas_ = 3.0, icp_sigma_deg_ = 0.2;
  static constexpr double kMaxMeshCells = 1 << 25;         // 13 bytes a cell: 416 MiB a volume
  static constexpr std::size_t kMaxKnownPoints = 1 << 21;  // ~100 bytes a point with its covariance
  std::string mesh_ = "tsdf";
  std::string registration_ = "joint";
  double point_sigma_ = 0.002;
  int pair_points_ = 200, joint_rounds_ = 20;
  bool anchor_ = true;
  double env_margin_ = 0.5;
  static constexpr int kGicpNeighbours = 20;  // PCL's GICP default (k_correspondences_)
  static constexpr int kMinPairMatches = 30;
  static constexpr std::size_t kPartners = 8;
  static constexpr double kSettled = 1e-5;  // largest change of a correction (m, rad) in a settled round
  static constexpr double kHuberSigmas = 3.0;
  static constexpr float kMinNormalCos = 0.7071f;  // 45 degrees
  double mesh_voxel_ = 0.003;
  int mesh_trunc_ = 3;
};

}  // namespace vantage::modeler

VANTAGE_EXPORT_MODELER(
    pose_icp, vantage::modeler::PoseIcp,
    "register clouds from the UAV's pose, refine with ICP/GICP, fuse and filter; writes model.ply and "
    "model_mesh.ply")
