#include <gtest/gtest.h>

#include <map>
#include <tuple>

#include "test_support.hpp"
#include "vantage/roles/collision_checker.hpp"
#include "vantage/roles/optimizer.hpp"
#include "vantage/roles/scorer.hpp"

using namespace vantage;

namespace {
// A known score field: a paraboloid peaking at `peak`; counts how often each position is scored.
class FieldScorer : public Scorer {
 public:
  void configure(const PlanningContext&) override {}
  void scoreBatch(const std::vector<View>& views, std::vector<double>& scores) override {
    for (std::size_t i = 0; i < views.size(); ++i) {
      const Eigen::Vector3d& p = views[i].position_m;
      ++calls[std::make_tuple(std::lround(p.x() * 100), std::lround(p.y() * 100), std::lround(p.z() * 100))];
      scores[i] = 100.0 - (p - peak).squaredNorm();
    }
  }
  Eigen::Vector3d peak{0.3, -0.2, 1.4};
  std::map<std::tuple<long, long, long>, int> calls;
};

class BoxObstacle : public CollisionChecker {
 public:
  void configure(const PlanningContext&) override {}
  bool isFree(const Eigen::Vector3d& p) const override { return !blocked.contains(p); }
  bool isSegmentFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const override {
    return isFree(a) && isFree(b);
  }
  Box3d blocked;  // empty: nothing blocked
};
}  // namespace

TEST(HillClimb, ReachesTheLocalMaximumAndNeverScoresAViewTwice) {
  WorldModel map;
  const PlanningContext ctx = test::makeContext(map);
  FieldScorer field;
  BoxObstacle free;
  auto opt = test::makeOptimizer(ctx, "hill_climb", field, free);
  const std::vector<View> initial = {View({-0.5, 0.5, 1.0}, 0, 0), View({0.0, 0.0, 1.0}, 1.0, 0.2)};
  std::vector<double> scores = {0, 0};
  field.scoreBatch(initial, scores);
  const OptimizerResult r = opt->optimize(initial, scores);
  // From (0, 0, 1) in 0.1 m steps the lattice point nearest the peak is (0.3, -0.2, 1.4).
  EXPECT_EQ(r.seed_index, 1);
  EXPECT_TRUE(r.best.position_m.isApprox(Eigen::Vector3d(0.3, -0.2, 1.4), 1e-9));
  EXPECT_NEAR(r.best_score, 100.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.best.yaw_rad, 1.0);  // orientation of the seed view is kept
  for (const auto& [pos, n] : field.calls) EXPECT_EQ(n, 1) << "a view was scored twice";
  // 9 moves; each step scores the new neighbours only: the cache saves the way back.
  EXPECT_GT(r.cache_hits, 0u);
  EXPECT_EQ(r.evaluations + 2, field.calls.size());
  for (const auto& e : r.evaluated) EXPECT_EQ(e.kind, ViewKind::Climb);
}

TEST(HillClimb, WithoutTheCacheItScoresMore) {
  WorldModel map;
  const PlanningContext ctx = test::makeContext(map);
  FieldScorer field;
  BoxObstacle free;
  const std::vector<View> initial = {View({0.0, 0.0, 1.0}, 0, 0)};
  std::vector<double> scores(1);
  field.scoreBatch(initial, scores);
  auto cached = test::makeOptimizer(ctx, "hill_climb", field, free);
  auto uncached = test::makeOptimizer(ctx, "hill_climb", field, free, "{cache: false}");
  const auto a = cached->optimize(initial, scores);
  const auto b = uncached->optimize(initial, scores);
  EXPECT_TRUE(a.best.position_m.isApprox(b.best.position_m));
  EXPECT_EQ(a.evaluations + a.cache_hits, b.evaluations);
}

TEST(HillClimb, SkipsCollidingNeighbours) {
  WorldModel map;
  const PlanningContext ctx = test::makeContext(map);
  FieldScorer field;
  BoxObstacle wall;
  wall.blocked = Box3d(Eigen::Vector3d(0.15, -1, 0), Eigen::Vector3d(0.25, 1, 3));  // the plane x = 0.2
  auto opt = test::makeOptimizer(ctx, "hill_climb", field, wall);
  const std::vector<View> initial = {View({0.0, 0.0, 1.0}, 0, 0)};
  std::vector<double> scores(1);
  field.scoreBatch(initial, scores);
  const auto r = opt->optimize(initial, scores);
  EXPECT_NEAR(r.best.position_m.x(), 0.1, 1e-9);  // stuck in front of the wall
  bool rejected = false;
  for (const auto& e : r.evaluated) rejected |= e.kind == ViewKind::Rejected;
  EXPECT_TRUE(rejected);
  for (const auto& [pos, n] : field.calls) EXPECT_NE(std::get<0>(pos), 20) << "a blocked view was scored";
}

// orientation: target turns every neighbour to the target box's centre, (0, 0, 1); the start
// keeps its initial view's orientation (its score is the initial view's).
TEST(HillClimb, TargetOrientationTurnsEveryNeighbourToTheTargetCentre) {
  WorldModel map;
  const PlanningContext ctx = test::makeContext(map);
  FieldScorer field;
  BoxObstacle free;
  auto opt = test::makeOptimizer(ctx, "hill_climb", field, free, "{orientation: target}");
  const std::vector<View> initial = {View({0.6, 0.5, 1.0}, 1.0, 0.2)};
  std::vector<double> scores = {0};
  field.scoreBatch(initial, scores);
  const OptimizerResult r = opt->optimize(initial, scores);
  // The field does not depend on the orientation: the same climb to (0.3, -0.2, 1.4).
  EXPECT_TRUE(r.best.position_m.isApprox(Eigen::Vector3d(0.3, -0.2, 1.4), 1e-9));
  ASSERT_GT(r.evaluated.size(), 6u);
  test::expectEveryViewFaces(r.evaluated, Eigen::Vector3d(0, 0, 1));
  // By hand: from (0.3, -0.2, 1.4) the centre lies at (-0.3, 0.2, -0.4), so the camera looks down by
  // atan(0.4 / sqrt(0.13)).
  EXPECT_NEAR(r.best.yaw_rad, std::atan2(0.2, -0.3), 1e-12);
  EXPECT_NEAR(r.best.tilt_rad, 0.8372150032, 1e-9);
}
