#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>
#include <random>
#include <vector>

#include "vantage/nearest_points.hpp"

namespace vantage {
namespace {

using Points = std::vector<Eigen::Vector3f>;

NearestPoints gridOf(const Points& pts, std::size_t k_hint, double cell_m = 0) {
  return NearestPoints(pts.empty() ? nullptr : pts[0].data(), pts.size(), 3, k_hint, cell_m);
}

std::vector<float> nearest(const NearestPoints& grid, const Eigen::Vector3f& q, std::size_t k) {
  std::vector<float> d2;
  grid.nearest(q.data(), k, d2);
  return d2;
}

// Every point's squared distance, as nanoflann's L2 computes it, the k smallest ascending.
std::vector<float> bruteForce(const Points& pts, const Eigen::Vector3f& q, std::size_t k) {
  std::vector<float> all;
  for (const auto& p : pts) {
    float s = 0.0f;
    for (int a = 0; a < 3; ++a) {
      const float diff = q[a] - p[a];
      s += diff * diff;
    }
    if (s < std::numeric_limits<float>::max()) all.push_back(s);
  }
  std::sort(all.begin(), all.end());
  all.resize(std::min(all.size(), k));
  return all;
}

struct Adaptor {
  const Points& pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  float kdtree_get_pt(std::size_t i, std::size_t d) const { return pts[i][int(d)]; }
  template <class B>
  bool kdtree_get_bbox(B&) const {
    return false;
  }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Adaptor>, Adaptor, 3, std::size_t>;

std::vector<float> kdTree(const Tree& tree, const Eigen::Vector3f& q, std::size_t k) {
  std::vector<std::size_t> idx(k);
  std::vector<float> d2(k);
  d2.resize(tree.knnSearch(q.data(), k, idx.data(), d2.data()));
  return d2;
}

// 6,000 points of a sphere's surface (0.5 m about `centre`, 5 mm noise) and 30 strays scattered
// 3 m about (strays_x, 0, 0).
Points noisySphere(std::mt19937& rng, const Eigen::Vector3f& centre, float strays_x) {
  std::normal_distribution<float> g(0.0f, 1.0f);
  Points pts;
  for (int i = 0; i < 6000; ++i) {
    Eigen::Vector3f d(g(rng), g(rng), g(rng));
    pts.push_back(centre + d.normalized() * (0.5f + 0.005f * g(rng)));
  }
  for (int i = 0; i < 30; ++i) pts.emplace_back(strays_x + 3 * g(rng), 3 * g(rng), 3 * g(rng));
  return pts;
}

TEST(NearestPoints, FindsTheNearestOfPointsOnALineByHand) {
  // x = 0, 1, 2, 4, 8 on the x axis.
  const Points line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {4, 0, 0}, {8, 0, 0}};
  for (double cell : {0.0, 0.5, 1.0, 100.0}) {  // chosen, many rings, one a point, one for all
    SCOPED_TRACE(cell);
    const NearestPoints grid = gridOf(line, 3, cell);
    EXPECT_EQ(grid.size(), 5u);
    EXPECT_EQ(nearest(grid, {0, 0, 0}, 3), (std::vector<float>{0, 1, 4}));
    EXPECT_EQ(nearest(grid, {5, 0, 0}, 2), (std::vector<float>{1, 9}));  // x = 4, then 2 or 8
    EXPECT_EQ(nearest(grid, {8, 3, 4}, 1), (std::vector<float>{25}));
    // Outside the points' box: 10 beyond the last along x, 2 off the axis.
    EXPECT_EQ(nearest(grid, {18, 0, 2}, 2), (std::vector<float>{104, 200}));
    EXPECT_EQ(nearest(grid, {-3, 0, 0}, 9), (std::vector<float>{9, 16, 25, 49, 121}));  // fewer than k
  }
}

TEST(NearestPoints, LeavesOutWhatIsNotFiniteAsTheKdTreeDoes) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const Points pts = {{0, 0, 0}, {nan, 0, 0}, {1, 0, 0}, {0, inf, 0}, {3, 0, 0}};
  const NearestPoints grid = gridOf(pts, 2);
  EXPECT_EQ(grid.size(), 3u);
  EXPECT_EQ(nearest(grid, {0, 0, 0}, 4), (std::vector<float>{0, 1, 9}));
  EXPECT_TRUE(nearest(grid, {nan, 0, 0}, 2).empty());
  EXPECT_TRUE(nearest(grid, {0, 0, -inf}, 2).empty());
  EXPECT_TRUE(nearest(grid, {0, 0, 0}, 0).empty());
  EXPECT_TRUE(nearest(gridOf({}, 2), {0, 0, 0}, 2).empty());
  EXPECT_EQ(gridOf({{nan, nan, nan}}, 2).size(), 0u);
}

TEST(NearestPoints, GivesTheKdTreesDistancesOnANoisySurfaceWithOutliers) {
  // A sphere's surface, 5 mm noise, some stray points far out, and queries in and around it.
  std::mt19937 rng(7);
  std::normal_distribution<float> g(0.0f, 1.0f);
  Points pts = noisySphere(rng, {0.3f, -1.2f, 2.0f}, 0.0f);
  pts.push_back(pts[10]);  // a duplicate: two points at distance 0
  Points queries(pts.begin(), pts.begin() + 500);
  for (int i = 0; i < 200; ++i) queries.emplace_back(5 * g(rng), 5 * g(rng), 5 * g(rng));
  const Adaptor adaptor{pts};
  Tree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  for (double cell : {0.0, 0.002, 0.05, 10.0}) {
    SCOPED_TRACE(cell);
    const NearestPoints grid = gridOf(pts, 17, cell);
    EXPECT_EQ(grid.size(), pts.size());
    for (std::size_t k : {std::size_t(1), std::size_t(17)})
      for (const auto& q : queries) {
        const std::vector<float> found = nearest(grid, q, k);
        ASSERT_EQ(found, bruteForce(pts, q, k));
        ASSERT_EQ(found, kdTree(tree, q, k));
      }
  }
}

TEST(NearestPoints, GivesUpBeyondItsRingsOnlyWhereTheAnswerLiesThere) {
  // Points on the x axis, cells 1 m from x = 0: x = 4.5 is the middle of cell 4, its neighbours
  // 2.5 and 6.5 two cells away, and the grid is one cell high and deep (its own faces there).
  const Points line = {{0, 0, 0}, {0.5f, 0, 0}, {2.5f, 0, 0}, {4.5f, 0, 0}, {6.5f, 0, 0}, {9, 0, 0}};
  const NearestPoints grid = gridOf(line, 1, 1.0);
  std::vector<float> d2;
  const Eigen::Vector3f middle(4.5f, 0.1f, 0.0f), beyond(-5.0f, 0.0f, 0.0f), off(4.5f, 6.5f, 0.0f);
  // 0.1 from x = 4.5, nearer than the cell's faces (0.5): ring 0 answers.
  EXPECT_TRUE(grid.nearest(middle.data(), 1, d2, 0));
  EXPECT_EQ(d2, bruteForce(line, middle, 1));
  // Its 3 nearest take ring 2 (x = 2.5 and 6.5).
  EXPECT_FALSE(grid.nearest(middle.data(), 3, d2, 1));
  EXPECT_TRUE(d2.empty());
  EXPECT_TRUE(grid.nearest(middle.data(), 3, d2, 2));
  EXPECT_EQ(d2, bruteForce(line, middle, 3));
  // Before the grid's box the query is clamped to cell 0, whose two points are nearer than
  // cell 1's face (6 m): ring 0 answers.
  EXPECT_TRUE(grid.nearest(beyond.data(), 2, d2, 0));
  EXPECT_EQ(d2, (std::vector<float>{25, 30.25f}));
  // 6.5 m off the axis the answer (x = 4.5) is sure only once no face is nearer than 6.5 m:
  // after ring 5, where the cube has reached both of the grid's ends.
  EXPECT_FALSE(grid.nearest(off.data(), 1, d2, 4));
  EXPECT_TRUE(grid.nearest(off.data(), 1, d2, 5));
  EXPECT_EQ(d2, (std::vector<float>{42.25f}));
}

TEST(NearestPoints, SizesItsCellsForTheNeighboursOfASurfacesPoint) {
  // A 1 m square sampled every 1 cm (10,201 points): half of 16 neighbours a cell wants a cell
  // about sqrt(8) cm wide; the volume's guess (1 m / 21.7) would hold about 21 points.
  Points square;
  for (int i = 0; i <= 100; ++i)
    for (int j = 0; j <= 100; ++j) square.emplace_back(0.01f * float(i), 0.01f * float(j), 0.0f);
  const double cell = gridOf(square, 16).cell();
  EXPECT_GT(cell, 0.02);
  EXPECT_LT(cell, 0.045);
  EXPECT_DOUBLE_EQ(gridOf(square, 16, 0.1).cell(), 0.1);
}

TEST(NearestPoints, TellsWhetherAPointLiesWithinARadiusByHand) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Points line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {4, 0, 0}, {8, 0, 0}};
  for (double cell : {0.0, 0.5, 1.0, 100.0}) {
    SCOPED_TRACE(cell);
    const NearestPoints grid = gridOf(line, 1, cell);
    const auto within = [&](const Eigen::Vector3f& q, double r) { return grid.within(q.data(), r); };
    EXPECT_TRUE(within({3, 0, 0}, 1.0));  // x = 2 and 4, both exactly 1 away
    EXPECT_FALSE(within({3, 0, 0}, 0.999));
    EXPECT_TRUE(within({6, 0, 0}, 2.0));
    EXPECT_FALSE(within({6, 0, 0}, 1.999));
    // x = 8 alone, exactly 1 away, in the cell that begins where the radius ends (cells 0.5, 1).
    EXPECT_TRUE(within({7, 0, 0}, 1.0));
    EXPECT_FALSE(within({7, 0, 0}, 0.999));
    EXPECT_TRUE(within({8, 3, 4}, 5.0));  // 3-4-5 off the last point
    EXPECT_FALSE(within({8, 3, 4}, 4.9999));
    EXPECT_TRUE(within({11, 0, 4}, 5.0));  // outside the points' box
    EXPECT_FALSE(within({-3, 0, 0}, 2.9));
    EXPECT_TRUE(within({4, 0, 0}, 0.0));  // on a point
    EXPECT_FALSE(within({4, 0, 0}, -1.0));
    EXPECT_FALSE(within({nan, 0, 0}, 100.0));
    EXPECT_FALSE(within({0, 0, 0}, nan));
    // Far outside, and a reach without end: cells clamped before they become integers (UBSan
    // would flag a float-to-long overflow).
    EXPECT_TRUE(within({1e30f, 0, 0}, std::numeric_limits<double>::infinity()));
    EXPECT_FALSE(within({-3e38f, 0, 0}, 1e30));
    // 3e38 m off, the float squared distance overflows to infinity: no point is at a finite
    // distance, as the k-d tree's search says too.
    EXPECT_FALSE(within({3e38f, 0, 0}, 1e39));
    EXPECT_TRUE(nearest(grid, {3e38f, 0, 0}, 1).empty());
  }
  const Eigen::Vector3f origin(0, 0, 0);
  EXPECT_FALSE(gridOf({}, 1).within(origin.data(), 1e9));
}

TEST(NearestPoints, SaysWithinExactlyWhereTheNearestDistanceIs) {
  // The noisy sphere and strays again; radii at the nearest point's distance of each query (as
  // the evaluation compares it: the root in double of nanoflann's float squared distance) and
  // the double just below it, so a margin too small or too wide shows.
  std::mt19937 rng(11);
  std::normal_distribution<float> g(0.0f, 1.0f);
  const Points pts = noisySphere(rng, {10.3f, -1.2f, 2.0f}, 10.0f);
  Points queries;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3f& p = pts[std::size_t(i) * 15];
    queries.push_back(p + 0.004f * Eigen::Vector3f(g(rng), g(rng), g(rng)));
  }
  for (int i = 0; i < 100; ++i) queries.emplace_back(10 + 4 * g(rng), 4 * g(rng), 4 * g(rng));
  const Adaptor adaptor{pts};
  Tree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  std::size_t near = 0, far = 0;
  for (double cell : {0.0, 0.005, 0.05, 10.0}) {
    SCOPED_TRACE(cell);
    const NearestPoints grid = gridOf(pts, 1, cell);
    for (const auto& q : queries) {
      const double d = std::sqrt(double(kdTree(tree, q, 1).at(0)));
      EXPECT_TRUE(grid.within(q.data(), d)) << d;
      EXPECT_FALSE(grid.within(q.data(), std::nextafter(d, 0.0))) << d;
      for (double r : {0.001, 0.005, 0.01, 0.1}) EXPECT_EQ(grid.within(q.data(), r), d <= r) << d << " " << r;
      near += d <= 0.005;
      far += d > 0.005;
    }
  }
  EXPECT_GT(near, 4u * 50u) << "both answers, often, at 5 mm";
  EXPECT_GT(far, 4u * 50u);
}

}  // namespace
}  // namespace vantage
