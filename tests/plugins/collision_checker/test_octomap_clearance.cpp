#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "test_support.hpp"
#include "vantage/roles/collision_checker.hpp"

using namespace vantage;

TEST(OctomapClearance, RejectsAViewInsideAnObstacle) {
  WorldModel map;
  const Eigen::Vector3d obstacle(0.5125, 0.5125, 1.0125);  // a cell centre
  map.setCell(obstacle, 0.9);
  map.finishEdits();
  const PlanningContext ctx = test::makeContext(map);
  auto cc = test::makeCollisionChecker(ctx, "octomap_clearance", "{clearance_m: 0.2}");
  EXPECT_FALSE(cc->isFree(obstacle));
  EXPECT_FALSE(cc->isFree(obstacle + Eigen::Vector3d(0.15, 0, 0)));  // closer than the clearance
  EXPECT_TRUE(cc->isFree(obstacle + Eigen::Vector3d(0.25, 0, 0)));
  EXPECT_TRUE(cc->isFree(obstacle + Eigen::Vector3d(0.15, 0.15, 0.1)));  // 0.235 m away
  EXPECT_FALSE(cc->isFree({5, 0, 1}));                                   // outside the workspace
  EXPECT_FALSE(cc->isSegmentFree(obstacle - Eigen::Vector3d(1, 0, 0), obstacle + Eigen::Vector3d(1, 0, 0)));
  EXPECT_TRUE(cc->isSegmentFree(obstacle - Eigen::Vector3d(1, 0.5, 0), obstacle + Eigen::Vector3d(1, -0.5, 0)));
}

TEST(OctomapClearance, FollowsTheMapAndCanTreatUnknownAsOccupied) {
  WorldModel map;
  const PlanningContext ctx = test::makeContext(map);
  auto cc = test::makeCollisionChecker(ctx, "octomap_clearance", "{clearance_m: 0.1}");
  EXPECT_TRUE(cc->isFree({1, 1, 1}));
  map.setCell({1, 1, 1}, 0.95);
  map.finishEdits();  // new revision: the checker rebuilds its distance field
  EXPECT_FALSE(cc->isFree({1, 1, 1}));
  auto cautious = test::makeCollisionChecker(ctx, "octomap_clearance", "{clearance_m: 0.1, unknown_is_occupied: true}");
  EXPECT_FALSE(cautious->isFree({-1, -1, 1}));  // never observed
  // Carve a free corridor: a cell observed free with a known-free neighbourhood is free.
  for (int i = 0; i < 40; ++i)  // cell centres of [-1.5, -0.5]^2 x [0.5, 1.5]
    for (int j = 0; j < 40; ++j)
      for (int k = 0; k < 40; ++k)
        map.setCell({-1.5 + 0.025 * (i + 0.5), -1.5 + 0.025 * (j + 0.5), 0.5 + 0.025 * (k + 0.5)}, 0.2);
  map.finishEdits();
  EXPECT_TRUE(cautious->isFree({-1, -1, 1}));
  EXPECT_FALSE(cautious->isFree({-0.55, -1, 1}));  // unknown cells 0.05 m away
}

// The distance field against brute force on random maps.
TEST(OctomapClearance, DistanceFieldMatchesBruteForce) {
  WorldModel map;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> occupied;
  for (int i = 0; i < 40; ++i) {
    Eigen::Vector3d p(u(rng), u(rng), 1.0 + u(rng));
    map.setCell(p, 0.9);
    // The cell centre is what the checker measures to.
    for (int a = 0; a < 3; ++a) p[a] = (std::floor(p[a] / 0.025) + 0.5) * 0.025;
    occupied.push_back(p);
  }
  map.finishEdits();
  const PlanningContext ctx = test::makeContext(map);
  auto cc = test::makeCollisionChecker(ctx, "octomap_clearance", "{clearance_m: 0.17}");
  int disagreements = 0;
  for (int k = 0; k < 3000; ++k) {
    // Query at cell centres inside the workspace (z >= 0.1): the field is exact there.
    Eigen::Vector3d q(u(rng), u(rng), 1.1 + 0.9 * u(rng));
    for (int a = 0; a < 3; ++a) q[a] = (std::floor(q[a] / 0.025) + 0.5) * 0.025;
    double d = 1e9;
    for (const auto& o : occupied) d = std::min(d, (o - q).norm());
    disagreements += cc->isFree(q) != (d > 0.17);
  }
  EXPECT_EQ(disagreements, 0);
}

// The field follows obstacles that come and go: a few new cells near each other (the checker
// then updates only the box around them), cells spread over the map (a new field), no change,
// and cells that became free. Each time every answer agrees with a brute-force search.
TEST(OctomapClearance, FollowsObstaclesThatAreAddedAndRemoved) {
  WorldModel map;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> occupied;
  const auto centre = [](Eigen::Vector3d p) {
    for (int a = 0; a < 3; ++a) p[a] = (std::floor(p[a] / 0.025) + 0.5) * 0.025;
    return p;
  };
  const auto add = [&](const Eigen::Vector3d& p) {
    map.setCell(p, 0.9);
    occupied.push_back(centre(p));
  };
  for (int i = 0; i < 20; ++i) add({u(rng), u(rng), 1.0 + u(rng)});
  map.finishEdits();
  const PlanningContext ctx = test::makeContext(map);
  auto cc = test::makeCollisionChecker(ctx, "octomap_clearance", "{clearance_m: 0.17}");
  const auto disagreements = [&] {
    int wrong = 0;
    for (int k = 0; k < 3000; ++k) {
      const Eigen::Vector3d q = centre({u(rng), u(rng), 1.1 + 0.9 * u(rng)});
      double d = 1e9;
      for (const auto& o : occupied) d = std::min(d, (o - q).norm());
      wrong += cc->isFree(q) != (d > 0.17);
    }
    return wrong;
  };
  EXPECT_EQ(disagreements(), 0);
  const Eigen::Vector3d cluster(0.3101, -0.2033, 1.2077);  // off the cells' faces
  for (int i = 0; i < 5; ++i) add(cluster + Eigen::Vector3d(0.025 * i, 0.0125 * i, 0));
  map.finishEdits();
  EXPECT_FALSE(cc->isFree(centre(cluster) + Eigen::Vector3d(0, 0.1, 0)));
  EXPECT_EQ(disagreements(), 0);
  for (int i = 0; i < 20; ++i) add({u(rng), u(rng), 1.0 + u(rng)});
  map.finishEdits();
  EXPECT_EQ(disagreements(), 0);
  map.finishEdits();  // a new revision, the same obstacles
  EXPECT_EQ(disagreements(), 0);
  for (int i = 0; i < 5; ++i) map.setCell(occupied[20 + std::size_t(i)], 0.2);  // the cluster, free again
  occupied.erase(occupied.begin() + 20, occupied.begin() + 25);
  map.finishEdits();
  EXPECT_TRUE(cc->isFree(centre(cluster) + Eigen::Vector3d(0, 0.1, 0)) ==
              std::all_of(occupied.begin(), occupied.end(), [&](const Eigen::Vector3d& o) {
                return (o - (centre(cluster) + Eigen::Vector3d(0, 0.1, 0))).norm() > 0.17;
              }));
  EXPECT_EQ(disagreements(), 0);
}
