#include <gtest/gtest.h>

#include <algorithm>

#include "test_support.hpp"
#include "vantage/roles/collision_checker.hpp"
#include "vantage/roles/optimizer.hpp"
#include "vantage/roles/scorer.hpp"

using namespace vantage;

namespace {
class Peak : public Scorer {
 public:
  void configure(const PlanningContext&) override {}
  void scoreBatch(const std::vector<View>& v, std::vector<double>& s) override {
    for (std::size_t i = 0; i < v.size(); ++i) s[i] = std::max(0.0, 1.0 - (v[i].position_m - peak).norm());
    calls += v.size();
  }
  Eigen::Vector3d peak{0.25, 0.08, 1.15};
  std::size_t calls = 0;
};
class HalfSpace : public CollisionChecker {
 public:
  void configure(const PlanningContext&) override {}
  bool isFree(const Eigen::Vector3d& p) const override { return p.z() < 1.2; }
  bool isSegmentFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const override {
    return isFree(a) && isFree(b);
  }
};
}  // namespace

TEST(ExhaustiveGrid, ScoresTheWholeGridAndKeepsTheBest) {
  WorldModel map;
  const PlanningContext ctx = test::makeContext(map);
  Peak peak;
  HalfSpace below;
  auto opt = test::makeOptimizer(ctx, "exhaustive_grid", peak, below, "{n: 4, step_m: 0.1, batch: 7}");
  const std::vector<View> initial = {View({0, 0, 1}, 0.5, 0.1), View({1, 1, 1}, 2.0, 0.1)};
  const auto r = opt->optimize(initial, {0, 0});
  // 2 x 4^3 = 128 grid views at offsets {-0.2, -0.1, 0, 0.1}; the highest is z = 1.1 < 1.2, so
  // none collides and all are scored. The best is the grid point nearest the peak.
  ASSERT_EQ(r.evaluated.size(), 128u);
  std::size_t rejected = 0;
  for (const auto& e : r.evaluated) rejected += e.kind == ViewKind::Rejected;
  EXPECT_EQ(rejected, 0u);
  EXPECT_EQ(peak.calls, 128u);
  EXPECT_TRUE(r.best.position_m.isApprox(Eigen::Vector3d(0.1, 0.1, 1.1), 1e-9));
  EXPECT_EQ(r.seed_index, 0);
  EXPECT_DOUBLE_EQ(r.best.yaw_rad, 0.5);
}

TEST(ExhaustiveGrid, RejectedViewsAreNotScored) {
  WorldModel map;
  const PlanningContext ctx = test::makeContext(map);
  Peak peak;
  HalfSpace below;
  auto opt = test::makeOptimizer(ctx, "exhaustive_grid", peak, below, "{n: 3, step_m: 0.1}");
  const auto r = opt->optimize({View({0, 0, 1.1}, 0, 0)}, {0});
  // Offsets {-0.1, 0, 0.1}: the layer at z = 1.2 collides (9 views).
  std::size_t rejected = 0;
  for (const auto& e : r.evaluated) rejected += e.kind == ViewKind::Rejected;
  EXPECT_EQ(rejected, 9u);
  EXPECT_EQ(peak.calls, 18u);
  EXPECT_EQ(r.evaluations, 18u);
}

// orientation: target turns every grid view to the target box's centre, (0, 0, 1) here.
TEST(ExhaustiveGrid, TargetOrientationTurnsEveryGridViewToTheTargetCentre) {
  WorldModel map;
  const PlanningContext ctx = test::makeContext(map);
  Peak peak;
  HalfSpace below;
  auto opt = test::makeOptimizer(ctx, "exhaustive_grid", peak, below, "{n: 2, step_m: 0.1, orientation: target}");
  const auto r = opt->optimize({View({1, 0, 1}, 0.5, 0.1)}, {0});
  ASSERT_EQ(r.evaluated.size(), 8u);  // offsets {-0.1, 0} per axis
  test::expectEveryViewFaces(r.evaluated, Eigen::Vector3d(0, 0, 1));
  // By hand at (0.9, -0.1, 0.9): the centre lies at (-0.9, 0.1, 0.1) from it, so yaw = pi - atan(1/9)
  // and the camera looks up by atan(0.1 / sqrt(0.82)).
  const auto at = std::find_if(r.evaluated.begin(), r.evaluated.end(), [](const EvaluatedView& e) {
    return e.view.position_m.isApprox(Eigen::Vector3d(0.9, -0.1, 0.9), 1e-12);
  });
  ASSERT_NE(at, r.evaluated.end());
  EXPECT_NEAR(at->view.yaw_rad, 3.0309354324, 1e-9);
  EXPECT_NEAR(at->view.tilt_rad, -0.1099858738, 1e-9);
}
