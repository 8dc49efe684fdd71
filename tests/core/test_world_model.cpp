#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "test_support.hpp"
#include "vantage/detail/octomap_ray.hpp"
#include "vantage/errors.hpp"
#include "vantage/world_model.hpp"

using namespace vantage;

namespace {
// One ray along +x through the centres of the cells of row (y, z) = (0, 0): from the centre of
// cell x = 0 to the centre of cell x = 40 at 0.025 m.
const Eigen::Vector3d kOrigin(0.0125, 0.0125, 0.0125);
const Eigen::Vector3f kHit(1.0125f, 0.0125f, 0.0125f);
const Eigen::Vector3d kFreeCell(0.5125, 0.0125, 0.0125);

double prob(double logodds) { return 1.0 / (1.0 + std::exp(-logodds)); }
double logit(double p) { return std::log(p / (1.0 - p)); }
}  // namespace

TEST(WorldModel, UnknownIsHalf) {
  WorldModel map;
  EXPECT_DOUBLE_EQ(map.occupancy({1, 2, 3}), 0.5);
  EXPECT_FALSE(map.isObserved({1, 2, 3}));
}

TEST(WorldModel, LogOddsUpdateMatchesEquation31) {
  WorldModel map;  // hit 0.7, miss 0.4, clamping [0.1192, 0.971]
  // After k updates with the uniform prior, L = k * L(z) (Eq. 3.1 in log-odds form).
  const double expected_hit[] = {0.7, prob(2 * logit(0.7)), prob(3 * logit(0.7)), prob(4 * logit(0.7)), 0.971};
  const double expected_miss[] = {0.4, prob(2 * logit(0.4)), prob(3 * logit(0.4)), prob(4 * logit(0.4)), 0.1192};
  // Hand values: 0.7, 0.84483, 0.92710, 0.96737, then 4 * 0.8473 + 0.8473 = 4.236 > logit(0.971): clamped.
  EXPECT_NEAR(expected_hit[1], 0.844828, 1e-6);
  EXPECT_NEAR(expected_miss[1], 0.307692, 1e-6);
  for (int k = 0; k < 5; ++k) {
    map.insertCloud({kHit}, kOrigin);
    EXPECT_NEAR(map.occupancy(kHit.cast<double>()), expected_hit[k], 1e-4) << "update " << k + 1;
    EXPECT_NEAR(map.occupancy(kFreeCell), expected_miss[k], 1e-4) << "update " << k + 1;
  }
  EXPECT_EQ(map.revision(), 5u);
}

TEST(WorldModel, SensorModelIsAParameter) {
  MapOptions o;
  o.prob_hit = 0.9;
  o.prob_miss = 0.2;
  WorldModel map(o);
  map.insertCloud({kHit}, kOrigin);
  EXPECT_NEAR(map.occupancy(kHit.cast<double>()), 0.9, 1e-5);
  EXPECT_NEAR(map.occupancy(kFreeCell), 0.2, 1e-5);
}

TEST(WorldModel, CountsUnknownCellsInABox) {
  WorldModel map;
  const Box3d box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, 0.1, 0.1));  // 4 x 4 x 4 cells
  EXPECT_EQ(map.countCells(box), 64u);
  EXPECT_EQ(map.countUnknown(box), 64u);
  map.insertCloud({kHit}, kOrigin);  // the ray crosses the 4 cells of row (0, 0) in the box
  EXPECT_EQ(map.countUnknown(box), 60u);
  // The thesis' 0.3 m target cube at 2.5 cm holds 12^3 cells.
  EXPECT_EQ(map.countCells(Box3d(Eigen::Vector3d(-0.15, -0.15, 0.85), Eigen::Vector3d(0.15, 0.15, 1.15))), 1728u);
}

TEST(WorldModel, SetCellClampsAndBumpsRevision) {
  WorldModel map;
  map.setCell({0.3, 0.3, 0.3}, 0.99);
  map.finishEdits();
  EXPECT_NEAR(map.occupancy({0.3, 0.3, 0.3}), 0.971, 1e-4);
  EXPECT_EQ(map.revision(), 1u);
}

TEST(WorldModel, WritesTheBytesOctoMapWrites) {
  WorldModel map;
  map.insertCloud({kHit, {1.3f, 0.2f, 0.4f}}, kOrigin);
  std::ostringstream ours, theirs;
  map.writeBinary(ours);
  ASSERT_TRUE(map.octree().writeBinaryConst(theirs));
  EXPECT_GT(ours.str().size(), 200u);
  EXPECT_EQ(ours.str(), theirs.str());
}

TEST(WorldModel, SavesAndLoadsBinaryOctoMap) {
  const std::string dir = test::tempDir("map");
  WorldModel map;
  map.insertCloud({kHit}, kOrigin);
  map.saveBinary(dir + "/map.bt");
  const WorldModel back = WorldModel::loadBinary(dir + "/map.bt");
  EXPECT_DOUBLE_EQ(back.resolution(), 0.025);
  // .bt keeps the maximum-likelihood state: occupied cells load at the upper clamp, free at the lower.
  EXPECT_GT(back.occupancy(kHit.cast<double>()), 0.9);
  EXPECT_LT(back.occupancy(kFreeCell), 0.2);
  EXPECT_DOUBLE_EQ(back.occupancy({5, 5, 5}), 0.5);
  EXPECT_FALSE(std::filesystem::exists(dir + "/map.bt.tmp." + std::to_string(::getpid())));
}

TEST(WorldModel, LoadErrorsNameTheFile) {
  const std::string dir = test::tempDir("badmap");
  try {
    WorldModel::loadBinary(dir + "/missing.bt");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.bt"), std::string::npos);
  }
  std::ofstream(dir + "/garbage.bt") << "not an octree";
  try {
    WorldModel::loadBinary(dir + "/garbage.bt");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("garbage.bt' is not an OctoMap"), std::string::npos);
  }
}

#include "vantage/capture.hpp"
#include "vantage/sim/depth_camera.hpp"
#include "vantage/sim/scene.hpp"

// The parallel insertion builds the same map as OctoMap's insertPointCloud: a 640 x 480 cloud of
// the validation scene, every leaf of either tree looked up in the other.
TEST(WorldModel, ParallelInsertionEqualsOctoMap) {
  const sim::Scene scene = sim::makeBuiltinScene("thesis_validation");
  const View view({0.54, 0, 1.31}, kPi, deg2rad(30.5));
  std::mt19937_64 rng(3);
  const auto cloud =
      toWorld(sim::DepthCamera(scene, CameraModel::primesense(), {}, 1).capture(view.T_world_camera(), rng),
              view.T_world_camera());
  ASSERT_GT(cloud.size(), 150000u);
  MapOptions o;
  o.max_range_m = 3.0;
  WorldModel fast(o), reference(o);
  for (int k = 0; k < 2; ++k) {  // twice: the second update meets observed cells
    fast.insertCloud(cloud, view.position_m, 2);
    reference.insertCloudReference(cloud, view.position_m);
  }
  std::size_t compared = 0;
  auto compare = [&](const WorldModel& a, const WorldModel& b) {
    for (auto it = a.octree().begin_leafs(), end = a.octree().end_leafs(); it != end; ++it) {
      const octomap::point3d c = it.getCoordinate();
      const octomap::OcTreeNode* n = b.octree().search(c);
      ASSERT_NE(n, nullptr);
      ASSERT_FLOAT_EQ(n->getLogOdds(), it->getLogOdds());
      ++compared;
    }
  };
  compare(fast, reference);
  compare(reference, fast);
  EXPECT_GT(compared, 10000u);
  // At 2 mm a cloud's rays span more cells than the update's bitmaps take (2^28): the hash-set
  // path, on every 400th point, must build OctoMap's map too.
  std::vector<Eigen::Vector3f> sparse;
  for (std::size_t i = 0; i < cloud.size(); i += 400) sparse.push_back(cloud[i]);
  o.resolution_m = 0.002;
  WorldModel fine(o), fine_reference(o);
  fine.insertCloud(sparse, view.position_m, 2);
  fine_reference.insertCloudReference(sparse, view.position_m);
  const Box3d span = fine.observedBounds();
  EXPECT_GT(span.sizes().prod() / std::pow(0.002, 3), double(1 << 28));
  compared = 0;
  compare(fine, fine_reference);
  compare(fine_reference, fine);
  EXPECT_GT(compared, 500000u);  // 1,302,160 leaves each way when written
}

// docs/reproduction.md's factor "3 frames a view": a cloud updates each cell once, with one sign,
// so inserting every cloud three times builds the map of one insertion with three times the
// log-odds of a hit and a miss, P = p^3 / (p^3 + (1 - p)^3), clamping included. Two views of the
// validation scene whose clouds meet the same cells, the second pushing hit cells to the clamp.
TEST(WorldModel, EachCloudInsertedThriceIsTheMapOfThriceTheLogOdds) {
  const sim::Scene scene = sim::makeBuiltinScene("thesis_validation");
  const View views[] = {View({0.54, 0, 1.31}, kPi, deg2rad(30.5)), View({0, 0.54, 1.31}, -kPi / 2, deg2rad(30.5))};
  MapOptions o;
  o.max_range_m = 3.0;
  WorldModel thrice(o);
  o.prob_hit = 0.343 / (0.343 + 0.027);   // 0.927027
  o.prob_miss = 0.064 / (0.064 + 0.216);  // 0.228571
  WorldModel once(o);
  std::mt19937_64 rng(5);
  for (const View& v : views) {
    const auto cloud = toWorld(
        sim::DepthCamera(scene, CameraModel::primesense(), {}, 4).capture(v.T_world_camera(), rng), v.T_world_camera());
    ASSERT_GT(cloud.size(), 5000u);
    for (int k = 0; k < 3; ++k) thrice.insertCloud(cloud, v.position_m, 2);
    once.insertCloud(cloud, v.position_m, 2);
  }
  std::size_t leaves = 0, clamped = 0;
  for (auto it = thrice.octree().begin_leafs(), end = thrice.octree().end_leafs(); it != end; ++it, ++leaves) {
    const octomap::OcTreeNode* n = once.octree().search(it.getCoordinate());
    ASSERT_NE(n, nullptr);
    ASSERT_NEAR(n->getLogOdds(), it->getLogOdds(), 1e-5);
    if (it->getLogOdds() >= thrice.octree().getClampingThresMaxLog()) ++clamped;
  }
  std::size_t once_leaves = 0;
  for (auto it = once.octree().begin_leafs(), end = once.octree().end_leafs(); it != end; ++it) ++once_leaves;
  EXPECT_EQ(leaves, once_leaves);
  EXPECT_GT(leaves, 10000u);
  EXPECT_GT(clamped, 100u);  // seen by both views: 6 x 0.847 = 5.1 is past logit(0.971) = 3.5
}

// insertCloud's walk lists the keys computeRayKeys lists, in its order, and refuses what it
// refuses: random rays in a 4 m cube, rays along the axes and the diagonals from cell centres
// and corners (where crossings tie), rays within one cell, and ends beyond the tree's keys.
TEST(WorldModel, RayWalkListsOctoMapsKeys) {
  octomap::OcTree tree(0.025);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  std::vector<std::pair<octomap::point3d, octomap::point3d>> rays;
  for (int i = 0; i < 20000; ++i)
    rays.emplace_back(octomap::point3d(u(rng), u(rng), u(rng)), octomap::point3d(u(rng), u(rng), u(rng)));
  const octomap::point3d centre(0.0125f, 0.0125f, 0.0125f), corner(0.025f, 0.05f, -0.075f);
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const octomap::point3d d{float(dx), float(dy), float(dz)};
        rays.emplace_back(centre, centre + d * 1.0f);
        rays.emplace_back(corner, corner + d * 0.75f);
        rays.emplace_back(centre, centre + d * 0.005f);  // inside the start's cell
      }
  rays.emplace_back(centre, octomap::point3d(1e5f, 0.0f, 0.0f));  // beyond +-819 m of keys
  rays.emplace_back(octomap::point3d(0.0f, -1e5f, 0.0f), centre);
  octomap::KeyRay expected;
  std::vector<octomap::OcTreeKey> walked;
  std::size_t keys = 0, refused = 0;
  for (const auto& [from, to] : rays) {
    walked.clear();
    const bool ok = detail::forEachRayKey(tree, from, to, [&](const octomap::OcTreeKey& k) { walked.push_back(k); });
    ASSERT_EQ(ok, tree.computeRayKeys(from, to, expected));
    refused += !ok;
    if (!ok) {
      EXPECT_TRUE(walked.empty());
      continue;
    }
    ASSERT_EQ(walked.size(), expected.size());
    std::size_t i = 0;
    for (const auto& k : expected) ASSERT_EQ(walked[i++], k) << "key " << i - 1 << " of the ray to " << to;
    keys += walked.size();
  }
  EXPECT_EQ(refused, 2u);
  EXPECT_GT(keys, 20000u * 50);  // a random ray crosses about 80 cells of 2.5 cm
}
