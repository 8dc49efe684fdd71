#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>

#include "test_support.hpp"
#include "vantage/errors.hpp"
#include "vantage/evaluation.hpp"
#include "vantage/nearest_points.hpp"
#include "vantage/sim/depth_camera.hpp"
#include "vantage/sim/scene.hpp"

using namespace vantage;
using namespace vantage::sim;

TEST(Mesh, PrimitivesHaveTheirArea) {
  EXPECT_NEAR(makeBox({1, 2, 3}).area(), 22.0, 1e-6);  // 2 (1*2 + 1*3 + 2*3)
  // A 96-gon cylinder: lateral 2 pi r h and two caps, within the polygon's 0.1 % deficit.
  const double r = 0.1, h = 0.2;
  EXPECT_NEAR(makeCylinder(r, h, 96).area(), 2 * M_PI * r * h + 2 * M_PI * r * r, 2e-3 * (2 * M_PI * r * (r + h)));
  const Box3d b = makeCylinder(r, h, 96).bounds();
  EXPECT_NEAR(b.sizes().z(), 0.2, 1e-6);
}

TEST(Mesh, LoadsEveryFormatAndRejectsBadFiles) {
  const std::string data = std::string(VANTAGE_TEST_DATA_DIR) + "/meshes/";
  for (const char* f : {"tetra.obj", "tetra.off", "tetra.ply", "tetra_binary.ply", "tetra.stl"}) {
    const Mesh m = loadMesh(data + f);
    EXPECT_EQ(m.triangles.size(), 4u) << f;
    // The unit right tetrahedron: three right triangles of 1/2 and one of sqrt(3)/2.
    EXPECT_NEAR(m.area(), 1.5 + std::sqrt(3.0) / 2, 1e-5) << f;
  }
  // A quad among triangles is split in two: a unit square base (area 1) and four sides of
  // slant height sqrt(1.25) (area sqrt(1.25)/2 each).
  const Mesh p = loadMesh(data + "pyramid_quad_base.ply");
  EXPECT_EQ(p.triangles.size(), 6u);
  EXPECT_NEAR(p.area(), 1.0 + 2 * std::sqrt(1.25), 1e-5);
}

// Broken files are refused with the file named, before Assimp can crash, spin or allocate what
// a header claims (each case below did one of those before the checks).
struct BadMesh {
  const char* file;
  const char* message;
};
class BadMeshes : public ::testing::TestWithParam<BadMesh> {};
TEST_P(BadMeshes, AreRefusedWithTheFileAndTheReason) {
  const std::string path = std::string(VANTAGE_TEST_DATA_DIR) + "/meshes/" + GetParam().file;
  try {
    loadMesh(path);
    FAIL() << "no error";
  } catch (const IoError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(GetParam().file), std::string::npos) << m;
    EXPECT_NE(m.find(GetParam().message), std::string::npos) << m;
  }
}
INSTANTIATE_TEST_SUITE_P(
    Files, BadMeshes,
    ::testing::Values(BadMesh{"missing.ply", "does not exist"},
                      BadMesh{"broken.ply", "declares 100000000 vertex, which need at least 800000000 bytes"},
                      BadMesh{"header_cut.ply", "the PLY header has no 'end_header'"},
                      BadMesh{"truncated_binary.ply", "is out of range"}, BadMesh{"bad_index.ply", "is out of range"},
                      BadMesh{"truncated.stl", "declares 1000 triangles"}, BadMesh{"points_only.ply", "no faces"},
                      BadMesh{"faces_cut_short.ply", "a face has no vertices"}),
    [](const ::testing::TestParamInfo<BadMesh>& i) {
      std::string n = i.param.file;
      for (auto& c : n)
        if (c == '.') c = '_';
      return n;
    });

TEST(Scene, BuiltinScenesPlaceTheTarget) {
  const Scene s = makeBuiltinScene("thesis_validation");
  EXPECT_TRUE(s.target.center_m.isApprox(Eigen::Vector3d(0, 0, 1.0)));
  EXPECT_DOUBLE_EQ(s.target.radius_m, 0.1);
  const Box3d b = s.targetMesh().bounds();
  EXPECT_NEAR(b.min().z(), 0.9, 1e-6);
  EXPECT_NEAR(b.max().z(), 1.1, 1e-6);
  // A ray towards the axis hits the cylinder's side at x = r.
  EXPECT_NEAR(s.intersect({2, 0, 1.0}, {-1, 0, 0}, 10), 1.9, 1e-5);
  // Straight down next to the stand: the floor at z = 0.
  EXPECT_NEAR(s.intersect({1, 1, 2}, {0, 0, -1}, 10), 2.0, 1e-5);
  for (const auto& name : cageObjects()) {
    const Scene c = makeBuiltinScene("cage", name);
    const Box3d tb = c.targetMesh().bounds();
    // Each procedural object fits its Table 5.4 bounding cylinder.
    EXPECT_NEAR(tb.min().z(), c.target.center_m.z() - c.target.height_m / 2, 1e-5) << name;
    EXPECT_LE(tb.max().z(), c.target.center_m.z() + c.target.height_m / 2 + 1e-5) << name;
    EXPECT_LE((tb.max() - tb.min()).head<2>().maxCoeff(), 2 * c.target.radius_m + 1e-5) << name;
  }
  EXPECT_THROW(makeBuiltinScene("cage", "piano"), ConfigError);
}

// The packets of 8 give every ray the distance the single-ray cast gives, to the bit: a 640-ray
// fan from each of 24 poses around the validation target (hits on the target, the stand and the
// floor, misses above the horizon), and fans of 1 to 9 rays (a packet's masked tail).
TEST(Scene, AFanCastsEachRayAsASingleCastDoes) {
  const Scene s = makeBuiltinScene("thesis_validation");
  std::vector<Eigen::Vector3d> dirs;
  std::vector<double> fan;
  std::size_t rays = 0, hits = 0;
  for (int k = 0; k < 24; ++k) {
    const double yaw = k * 2 * kPi / 24;
    const Eigen::Vector3d o(0.6 * std::cos(yaw), 0.6 * std::sin(yaw), 1.0 + 0.05 * (k % 5));
    for (std::size_t n : {std::size_t(640), std::size_t(1 + k % 9)}) {
      dirs.clear();
      for (std::size_t c = 0; c < n; ++c) {
        const double a = yaw + kPi + 0.5 * (double(c) / 640 - 0.5), tilt = -0.6 + 1.2 * double(c % 48) / 48;
        dirs.emplace_back(std::cos(a), std::sin(a), tilt);
      }
      fan.assign(n, 0.0);
      s.intersectFan(o, dirs.data(), n, 3.0, fan.data());
      for (std::size_t c = 0; c < n; ++c) {
        ASSERT_EQ(fan[c], s.intersect(o, dirs[c], 3.0)) << "pose " << k << " ray " << c;
        ++rays;
        hits += fan[c] > 0;
      }
    }
  }
  EXPECT_GT(hits, rays / 4);
  EXPECT_LT(hits, rays);  // some rays miss everything within 3 m
}

TEST(Scene, ObjectMeshIsFittedToItsSize) {
  const Scene s = makeBuiltinScene("thesis_validation", "", std::string(VANTAGE_TEST_DATA_DIR) + "/meshes/tetra.obj");
  const Box3d b = s.targetMesh().bounds();
  EXPECT_NEAR(b.min().z(), 0.9, 1e-5);
  EXPECT_LE(b.sizes().z(), 0.2 + 1e-6);
}

TEST(DepthCamera, PlaneAtKnownDistance) {
  Scene s;
  Pose at = Pose::Identity();
  at.translation() = Eigen::Vector3d(2.0 + 0.05, 0, 1);  // wall face at x = 2
  s.add({"wall", transformed(makeBox({0.1, 20, 20}), at), false});
  const CameraModel cam = CameraModel::primesense();
  DepthNoise none;
  none.enabled = false;
  const View view({0, 0, 1}, 0.0, 0.0);  // looking along +x
  std::mt19937_64 rng(1);
  const auto exact = DepthCamera(s, cam, none, 4).capture(view.T_world_camera(), rng);
  ASSERT_EQ(exact.size(), 160u * 120u);
  for (const auto& p : exact) ASSERT_NEAR(p.z(), 2.0, 1e-5);
  // With noise: sigma(2) = 0.0012 + 0.0019 * 1.6^2 = 0.006064 m.
  const auto noisy = DepthCamera(s, cam, DepthNoise{}, 2).capture(view.T_world_camera(), rng);
  double sum = 0, sq = 0;
  for (const auto& p : noisy) sum += p.z(), sq += double(p.z()) * p.z();
  const double mean = sum / noisy.size(), sd = std::sqrt(sq / noisy.size() - mean * mean);
  EXPECT_NEAR(mean, 2.0, 3e-4);
  EXPECT_NEAR(sd, 0.006064, 0.00025);
  // Outside [near, far] nothing returns.
  at.translation() = Eigen::Vector3d(0.3 + 0.05, 0, 1);
  Scene close;
  close.add({"wall", transformed(makeBox({0.1, 20, 20}), at), false});
  EXPECT_TRUE(DepthCamera(close, cam, none, 8).capture(view.T_world_camera(), rng).empty());
  at.translation() = Eigen::Vector3d(3.2 + 0.05, 0, 1);
  Scene far;
  far.add({"wall", transformed(makeBox({0.1, 20, 20}), at), false});
  EXPECT_TRUE(DepthCamera(far, cam, none, 8).capture(view.T_world_camera(), rng).empty());
}

// The rays are cast on threads and the noise drawn after them in pixel order: a noisy capture
// from the same generator state is the same cloud on one thread or several.
TEST(DepthCamera, SameNoisyCloudAtAnyThreadCount) {
  const Scene s = makeBuiltinScene("thesis_validation");
  const View view({0.6, 0.0, 1.2}, M_PI, 0.5);
  std::mt19937_64 a(11), b(11);
  const auto one = DepthCamera(s, CameraModel::primesense(), DepthNoise{}, 4, 1).capture(view.T_world_camera(), a);
  const auto three = DepthCamera(s, CameraModel::primesense(), DepthNoise{}, 4, 3).capture(view.T_world_camera(), b);
  ASSERT_GT(one.size(), 1000u);
  ASSERT_EQ(one.size(), three.size());
  for (std::size_t i = 0; i < one.size(); ++i) ASSERT_EQ(one[i], three[i]) << i;
  EXPECT_EQ(a(), b());  // as many draws
}

TEST(Evaluation, CoverageAndChamferOfKnownSets) {
  const Mesh plane = makeBox({1, 1, 0.001});
  const auto gt = sampleSurface(plane, 5000, 1);
  // Downward faces are left out: only the top face (and thin sides) is sampled.
  for (const auto& p : gt) ASSERT_GT(p.z(), -0.00051f);
  std::vector<Eigen::Vector3f> half;
  for (const auto& p : gt)
    if (p.x() < 0) half.push_back(p);
  EXPECT_NEAR(surfaceCoverage(gt, half, 0.001), 0.5, 0.03);
  std::vector<Eigen::Vector3f> shifted = gt;
  for (auto& p : shifted) p.z() += 0.01f;
  const SurfaceMetrics m = compareToGroundTruth(gt, shifted, 0.02);
  EXPECT_NEAR(m.accuracy_m, 0.01, 1e-3);
  EXPECT_NEAR(m.completeness_m, 0.01, 1e-3);
  EXPECT_NEAR(m.coverage, 1.0, 1e-9);
}

// meanNearestDistance is the mean of each query's nearest distance as the k-d tree gives it
// (float squared distance, its root in double), whether the grid answers (queries on a hollow
// sphere's shell of 60,000 points) or hands the query to the tree (its centre, 5 m from every
// point, beyond the grid's 16 rings: checked on the same grid), and for a cloud of one point.
TEST(Evaluation, MeanNearestDistanceIsTheBruteForceMeanNearOrFar) {
  std::mt19937 rng(3);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::vector<Eigen::Vector3f> shell, near, far;
  for (int i = 0; i < 60000; ++i) {
    const Eigen::Vector3f d(g(rng), g(rng), g(rng));
    shell.push_back(d.normalized() * 5.0f);
  }
  for (int i = 0; i < 300; ++i)
    near.push_back(shell[std::size_t(i) * 199] + 0.01f * Eigen::Vector3f(g(rng), g(rng), g(rng)));
  for (int i = 0; i < 20; ++i) far.push_back(0.2f * Eigen::Vector3f(g(rng), g(rng), g(rng)));
  const NearestPoints grid(shell[0].data(), shell.size(), 3, 1);
  std::vector<float> d2;
  for (const auto& q : far) ASSERT_FALSE(grid.nearest(q.data(), 1, d2, 16)) << "the tree answers these";
  for (const auto& q : near) ASSERT_TRUE(grid.nearest(q.data(), 1, d2, 16)) << "the grid answers these";
  const auto bruteMean = [](const std::vector<Eigen::Vector3f>& from, const std::vector<Eigen::Vector3f>& to) {
    double sum = 0;
    for (const auto& q : from) {
      float best = std::numeric_limits<float>::max();
      for (const auto& p : to) {
        float s = 0.0f;
        for (int a = 0; a < 3; ++a) {
          const float diff = q[a] - p[a];
          s += diff * diff;
        }
        best = std::min(best, s);
      }
      sum += std::sqrt(double(best));
    }
    return sum / double(from.size());
  };
  std::vector<Eigen::Vector3f> both = near;
  both.insert(both.begin() + 100, far.begin(), far.end());  // the tree's among the grid's
  for (const auto* queries : {&near, &far, &both}) {
    EXPECT_EQ(meanNearestDistance(*queries, shell, 2), bruteMean(*queries, shell));
    EXPECT_EQ(meanNearestDistance(*queries, shell, 1), bruteMean(*queries, shell));
  }
  EXPECT_GT(bruteMean(far, shell), 4.0);
  EXPECT_LT(bruteMean(near, shell), 0.05);
  const std::vector<Eigen::Vector3f> one{{3, 0, 4}};
  EXPECT_EQ(meanNearestDistance({{0, 0, 0}, {3, 0, 0}}, one, 2), (5.0 + 4.0) / 2);
  EXPECT_EQ(meanNearestDistance({}, one, 2), 0.0);
}

// Two points 1 m and 3 m down the optical axis. Turned 60 degrees about y, a point moves a chord
// 2 r sin(30 deg) = r. Shifted back by the near point's move, t = (-sin 60, 0, 1 - cos 60), the
// near point lands in place and the far one 2 m off ((3 sin 60, 0, 3 cos 60 - 3) + t =
// (sqrt 3, 0, -1)): the camera is 1 m from its place, the points 1 m on average. A pure shift
// moves every point by its length.
TEST(Evaluation, PointDisplacementOfAPoseErrorGrowsWithRange) {
  const std::vector<Eigen::Vector3f> points{{0, 0, 1}, {0, 0, 3}};
  const Pose truth = Pose::Identity();
  Pose turned = Pose::Identity();
  turned.linear() = Eigen::AngleAxisd(M_PI / 3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_NEAR(meanPointDisplacement(points, turned, truth), 2.0, 1e-12);  // (1 + 3) / 2
  Pose turned_back = turned;
  turned_back.translation() = Eigen::Vector3d(-std::sin(M_PI / 3), 0, 1 - std::cos(M_PI / 3));
  EXPECT_NEAR(turned_back.translation().norm(), 1.0, 1e-12);
  EXPECT_NEAR(meanPointDisplacement({points[0]}, turned_back, truth), 0.0, 1e-12);
  EXPECT_NEAR(meanPointDisplacement({points[1]}, turned_back, truth), 2.0, 1e-12);
  EXPECT_NEAR(meanPointDisplacement(points, turned_back, truth), 1.0, 1e-12);
  Pose shifted = Pose::Identity();
  shifted.translation() = Eigen::Vector3d(0.3, 0, 0.4);
  EXPECT_NEAR(meanPointDisplacement(points, shifted, truth), 0.5, 1e-12);
  // The same either way round, and nothing for no points.
  EXPECT_NEAR(meanPointDisplacement(points, truth, turned_back), 1.0, 1e-12);
  EXPECT_EQ(meanPointDisplacement({}, turned, truth), 0.0);
}

// markCovered's answer is "a point within the radius", by the nearest-point search's float
// distance: checked against brute force with the points' cells the radius wide (within a 0.3 m
// cube) and grown to fit their budget of two a point (two clusters 3 m and 100 m apart: a cell
// holds many points, or a whole cluster), with points placed exactly at the radius from a sample
// and one float beyond, and in two batches.
TEST(Evaluation, MarkCoveredIsTheBruteForceAnswerAtEveryCellSize) {
  // A power of two and samples on a 1/1024 m lattice: a point at the radius lies there exactly.
  const double radius = 1.0 / 128;
  const auto within = [&](const Eigen::Vector3f& q, const Eigen::Vector3f& p) {
    float d2 = 0;
    for (int a = 0; a < 3; ++a) {
      const float diff = q[a] - p[a];
      d2 += diff * diff;
    }
    return std::sqrt(double(d2)) <= radius;
  };
  for (const float spread : {0.3f, 3.f, 100.f}) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.f, 0.3f);
    std::vector<Eigen::Vector3f> samples, batch1, batch2;
    for (int i = 0; i < 2000; ++i) {
      Eigen::Vector3f q(u(rng), u(rng), u(rng));
      if (i % 2) q += Eigen::Vector3f::Constant(spread - 0.3f);  // two clusters, a diagonal `spread` apart
      q = (q * 1024.f).array().round().matrix() / 1024.f;
      samples.push_back(q);
    }
    for (int i = 0; i < 3000; ++i) {
      Eigen::Vector3f p = samples[std::size_t(i) % samples.size()] +
                          Eigen::Vector3f(u(rng) - 0.15f, u(rng) - 0.15f, u(rng) - 0.15f) * 0.1f;
      (i % 2 ? batch1 : batch2).push_back(p);
    }
    for (std::size_t k = 0; k < 200; ++k) {  // at the radius along an axis, and one float beyond
      const Eigen::Vector3f& q = samples[5 * k];
      const int axis = int(k % 3);
      Eigen::Vector3f at = q, beyond = q;
      at[axis] += float(radius);
      beyond[axis] = std::nextafter(at[axis], 1e9f);
      (k % 2 ? batch1 : batch2).push_back(k % 4 < 2 ? at : beyond);
    }
    std::vector<char> covered;
    std::size_t expected_first = 0, expected = 0;
    for (const auto& q : samples) {
      const bool one = std::any_of(batch1.begin(), batch1.end(), [&](const auto& p) { return within(q, p); });
      const bool two = std::any_of(batch2.begin(), batch2.end(), [&](const auto& p) { return within(q, p); });
      expected_first += one;
      expected += one || two;
    }
    ASSERT_GT(expected_first, 50u) << spread;             // the test sees covered samples
    ASSERT_LT(expected, samples.size() - 100) << spread;  // and uncovered ones
    EXPECT_EQ(markCovered(samples, batch1, radius, covered, 2), expected_first) << spread;
    EXPECT_EQ(markCovered(samples, batch2, radius, covered, 2), expected) << spread;
    std::vector<Eigen::Vector3f> both = batch1;
    both.insert(both.end(), batch2.begin(), batch2.end());
    EXPECT_DOUBLE_EQ(surfaceCoverage(samples, both, radius), double(expected) / double(samples.size())) << spread;
  }
}

namespace {
Mesh triangle(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c) {
  Mesh m;
  m.vertices = {a, b, c};
  m.triangles = {{0, 1, 2}};
  return m;
}
}  // namespace

TEST(Scene, DistanceToSurfaceIsThePointToTriangleDistance) {
  Scene s;
  s.add({"low", triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0}), true});
  s.add({"high", triangle({0, 0, 5}, {1, 0, 5}, {0, 1, 5}), false});
  s.add({"sliver", triangle({0, 0, 1}, {1, 0, 1}, {2, 0, 1}), false});  // zero area, as scans have
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NEAR(s.distanceToSurface({0.2f, 0.2f, 0.3f}, 1.0), 0.3, 1e-6);          // above the face
  EXPECT_NEAR(s.distanceToSurface({-0.3f, -0.4f, 0.f}, 1.0), 0.5, 1e-6);         // nearest a vertex (3-4-5)
  EXPECT_NEAR(s.distanceToSurface({0.5f, -0.2f, 0.f}, 1.0), 0.2, 1e-6);          // an edge
  EXPECT_NEAR(s.distanceToSurface({1.f, 1.f, 0.f}, 1.0), std::sqrt(0.5), 1e-6);  // the hypotenuse
  EXPECT_NEAR(s.distanceToSurface({0.2f, 0.2f, 4.9f}, 1.0), 0.1, 1e-6);          // the second object
  EXPECT_EQ(s.distanceToSurface({0.2f, 0.2f, 0.3f}, 0.1), inf);                  // beyond the limit
}

// A unit square at z = 0 as the target; a 2 mm grid over its half x <= 0.5, a fifth of the grid
// again 7 mm above it, and points far from any surface. Precision is then a ratio of counts, and
// recall the share of surface samples whose nearest grid point (found by rounding) is close enough.
TEST(Evaluation, FScoreOfAHandMadeCloudOnAKnownSurface) {
  Mesh square;
  square.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  square.triangles = {{0, 1, 2}, {0, 2, 3}};
  Scene scene;
  scene.add({"square", square, true});
  const auto samples = sampleSurface(square, 20000, 7);
  std::vector<Eigen::Vector3f> cloud;
  std::size_t on = 0, above = 0, far = 0;
  for (int i = 0; i <= 250; ++i)
    for (int j = 0; j <= 500; ++j) {
      cloud.emplace_back(0.002f * i, 0.002f * j, 0.f), ++on;
      if ((i * 501 + j) % 5 == 0) cloud.emplace_back(0.002f * i, 0.002f * j, 0.007f), ++above;
    }
  for (int k = 0; k < 1000; ++k) cloud.emplace_back(2.f + 0.001f * k, 2.f, 0.f), ++far;
  const double total = double(on + above + far);
  auto recalled = [&](double threshold) {
    std::size_t n = 0;
    for (const auto& p : samples) {
      const double gx = std::clamp(std::round(p.x() / 0.002), 0.0, 250.0) * 0.002;
      const double gy = std::clamp(std::round(p.y() / 0.002), 0.0, 500.0) * 0.002;
      n += std::hypot(p.x() - gx, p.y() - gy, double(p.z())) <= threshold;
    }
    return double(n) / double(samples.size());
  };
  // Two batches: the figures accumulate.
  const std::vector<Eigen::Vector3f> first(cloud.begin(), cloud.begin() + cloud.size() / 2),
      second(cloud.begin() + cloud.size() / 2, cloud.end());
  FScoreAccumulator acc(scene, samples, {0.005, 0.010});
  acc.add(first);
  acc.add(second);
  for (std::size_t k = 0; k < 2; ++k) {
    const double threshold = k == 0 ? 0.005 : 0.010;
    const FScore f = acc.result(k);
    EXPECT_DOUBLE_EQ(f.precision, threshold < 0.007 ? on / total : (on + above) / total) << threshold;
    EXPECT_NEAR(f.recall, recalled(threshold), 1e-12) << threshold;
    EXPECT_NEAR(f.recall, 0.5 + threshold, 0.01) << "the half square and a strip as wide as the threshold";
    EXPECT_DOUBLE_EQ(f.fscore, 2 * f.precision * f.recall / (f.precision + f.recall));
  }
  FScoreAccumulator none(scene, samples, {0.005});
  EXPECT_EQ(none.result().fscore, 0.0);
}

TEST(Scene, SceneFilesPlaceMeshesWithPoseAndScale) {
  const std::string dir = std::string(VANTAGE_TEST_DATA_DIR) + "/scenes/";
  const Scene s = loadSceneFile(dir + "mesh_scene.yaml");
  ASSERT_EQ(s.objects().size(), 3u);  // the floor, the plinth, the tetrahedron
  const Box3d b = s.targetMesh().bounds();
  // The unit tetrahedron scaled by 0.2, its base on the plinth's top (z = 0.5), yawed 90 deg.
  EXPECT_NEAR(b.min().z(), 0.5, 1e-6);
  EXPECT_NEAR(b.max().z(), 0.7, 1e-6);
  EXPECT_NEAR(b.sizes().x(), 0.2, 1e-6);
  EXPECT_NEAR(s.target.height_m, 0.2, 1e-6);
  EXPECT_NEAR(s.target.center_m.z(), 0.6, 1e-6);
  EXPECT_TRUE(s.workspace.max().isApprox(Eigen::Vector3d(1, 1, 2)));
  try {
    loadSceneFile(dir + "missing_mesh.yaml");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such.ply' does not exist"), std::string::npos) << e.what();
  }
  try {
    loadSceneFile(dir + "two_targets.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("exactly one object needs 'target: true' (found 2)"), std::string::npos);
  }
}

// A box is closed; without one triangle it has a border, with one flipped two edges run the same
// way twice, and a triangle that repeats a vertex is degenerate.
TEST(Mesh, ClosedSurfaceNeedsEveryEdgeOnceEachWay) {
  const Mesh box = makeBox({1, 2, 3});
  EXPECT_TRUE(isClosedSurface(box));
  Mesh open = box;
  open.triangles.pop_back();
  EXPECT_FALSE(isClosedSurface(open));
  Mesh flipped = box;
  std::swap(flipped.triangles[3][1], flipped.triangles[3][2]);
  EXPECT_FALSE(isClosedSurface(flipped));
  Mesh degenerate = box;
  degenerate.triangles.emplace_back(0, 0, 1);
  EXPECT_FALSE(isClosedSurface(degenerate));
  Mesh two = box;  // a second box sharing no vertex: still closed
  Mesh other = transformed(box, Pose(Eigen::Translation3d(5, 0, 0)));
  two.append(other);
  EXPECT_TRUE(isClosedSurface(two));
  EXPECT_FALSE(isClosedSurface(Mesh{}));
}

namespace {
// Points on the map's grid (cell centres at odd multiples of res / 2), count^3 of them around 0.
std::vector<Eigen::Vector3d> cellGrid(double res, int count) {
  std::vector<Eigen::Vector3d> c;
  const int half = count / 2;
  for (int i = 0; i < count; ++i)
    for (int j = 0; j < count; ++j)
      for (int k = 0; k < count; ++k)
        c.emplace_back((i - half + 0.5) * res, (j - half + 0.5) * res, (k - half + 0.5) * res);
  return c;
}
}  // namespace

TEST(Scene, EnclosesThePointsInsideAClosedMesh) {
  // A 0.2 m cube holds 8 x 8 x 8 of the 2.5 cm cell centres; a 12^3 grid puts two layers outside.
  Scene box;
  box.add({"box", makeBox({0.2, 0.2, 0.2}), true});
  int inside = 0;
  for (const auto& c : cellGrid(0.025, 12)) {
    const bool analytic = c.cwiseAbs().maxCoeff() < 0.1;
    EXPECT_EQ(box.encloses(c), analytic) << c.transpose();
    inside += analytic;
  }
  EXPECT_EQ(inside, 512);

  // Two overlapping closed parts enclose their union (a parity count would call the overlap
  // outside); a mesh facing inward encloses the same points.
  Scene two;
  two.add({"a", makeBox({0.2, 0.2, 0.2}), true});
  Pose shift = Pose::Identity();
  shift.translation() = Eigen::Vector3d(0.1, 0, 0);
  two.add({"b", transformed(makeBox({0.2, 0.2, 0.2}), shift), true});
  EXPECT_TRUE(two.encloses({0.05, 0.01, 0.02}));  // in both
  EXPECT_TRUE(two.encloses({0.17, 0.01, 0.02}));  // in b only
  EXPECT_FALSE(two.encloses({0.23, 0.01, 0.02}));
  Mesh inward = makeBox({0.2, 0.2, 0.2});
  for (auto& t : inward.triangles) std::swap(t[1], t[2]);
  Scene flipped;
  flipped.add({"inward", inward, true});
  EXPECT_TRUE(flipped.encloses({0.0125, -0.0375, 0.0625}));
  EXPECT_FALSE(flipped.encloses({0.1125, 0.0, 0.0}));

  // The validation cylinder (r 0.1, h 0.2, a 48-gon): its inside lies between the circles through
  // the polygon's edge midpoints (r cos(pi / 48)) and its corners (r), so the enclosed cell centres
  // number between the counts of those two circles.
  Scene cyl;
  cyl.add({"cylinder", makeCylinder(0.1, 0.2, 48), true});
  int n = 0, lo = 0, hi = 0;
  for (const auto& c : cellGrid(0.025, 12)) {
    const double rho = std::hypot(c.x(), c.y());
    const bool in_height = std::abs(c.z()) < 0.1;
    n += cyl.encloses(c);
    lo += in_height && rho < 0.1 * std::cos(M_PI / 48);
    hi += in_height && rho < 0.1;
  }
  EXPECT_GE(n, lo);
  EXPECT_LE(n, hi);
  EXPECT_GT(lo, 380);  // pi r^2 h / res^3 = 402 cells
}
