// Specific checks of the alternative optimizers, initializers, planners and collision checkers
// (the conformance suite covers what every plugin of a role must do).
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"
#include "vantage/roles/collision_checker.hpp"
#include "vantage/roles/initializer.hpp"
#include "vantage/roles/optimizer.hpp"
#include "vantage/roles/path_planner.hpp"
#include "vantage/roles/scorer.hpp"

using namespace vantage;

namespace {
// A smooth score field with its maximum at `peak`, and an open world.
class Bowl : public Scorer {
 public:
  void configure(const PlanningContext&) override {}
  void scoreBatch(const std::vector<View>& v, std::vector<double>& s) override {
    for (std::size_t i = 0; i < v.size(); ++i) s[i] = 10.0 - (v[i].position_m - peak).squaredNorm();
    calls += v.size();
  }
  Eigen::Vector3d peak{0.23, -0.17, 1.31};
  std::size_t calls = 0;
};
class Open : public CollisionChecker {
 public:
  void configure(const PlanningContext&) override {}
  bool isFree(const Eigen::Vector3d& p) const override { return p.z() > 0.2 && !blocked.contains(p); }
  bool isSegmentFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const override {
    for (int i = 0; i <= 200; ++i)
      if (!isFree(a + (b - a) * (i / 200.0))) return false;
    return true;
  }
  Box3d blocked;
};
struct Fixture {
  WorldModel map;
  test::ContextSpec spec;
  PlanningContext ctx = spec.make(map);
  Bowl bowl;
  Open open;
  std::vector<View> initial{View({0, 0, 1.0}, 0.3, 0.5), View({1, 1, 1.0}, 0.0, 0.5)};
  std::vector<double> scores = std::vector<double>(2);
  Fixture() { bowl.scoreBatch(initial, scores); }
  void remake() { ctx = spec.make(map); }
};
}  // namespace

TEST(Nlopt, EveryAlgorithmFindsThePeakAndReportsItsStatus) {
  for (const char* alg : {"cobyla", "bobyqa", "neldermead", "sbplx", "direct_l", "crs2"}) {
    SCOPED_TRACE(alg);
    Fixture f;
    auto opt = test::makeOptimizer(f.ctx, "nlopt", f.bowl, f.open,
                                   std::string("{algorithm: ") + alg + ", max_evaluations: 400}");
    const OptimizerResult r = opt->optimize(f.initial, f.scores);
    EXPECT_EQ(r.seed_index, 0);
    EXPECT_LT((r.best.position_m - f.bowl.peak).norm(), 0.03) << r.message;
    EXPECT_DOUBLE_EQ(r.best.yaw_rad, 0.3);  // position only by default
    EXPECT_LE(r.evaluations, 400u);
    EXPECT_EQ(r.evaluations, f.bowl.calls - 2);
    EXPECT_NE(r.message.find("NLOPT_"), std::string::npos) << r.message;
  }
}

TEST(Nlopt, CollisionsArePenalisedNotChosen) {
  Fixture f;
  f.open.blocked = Box3d(Eigen::Vector3d(0.1, -0.3, 1.2), Eigen::Vector3d(0.4, 0.0, 1.5));  // around the peak
  auto opt = test::makeOptimizer(f.ctx, "nlopt", f.bowl, f.open, "{algorithm: direct_l, max_evaluations: 300}");
  const OptimizerResult r = opt->optimize(f.initial, f.scores);
  EXPECT_TRUE(f.open.isFree(r.best.position_m));
  bool rejected = false;
  for (const auto& e : r.evaluated) rejected |= e.kind == ViewKind::Rejected;
  EXPECT_TRUE(rejected);
}

TEST(RandomSearch, BudgetBoundsAndSeed) {
  Fixture f;
  auto a = test::makeOptimizer(f.ctx, "random_search", f.bowl, f.open, "{budget: 300, half_extent_m: 0.5}");
  auto b = test::makeOptimizer(f.ctx, "random_search", f.bowl, f.open, "{budget: 300, half_extent_m: 0.5}");
  const auto ra = a->optimize(f.initial, f.scores), rb = b->optimize(f.initial, f.scores);
  EXPECT_EQ(ra.evaluations, 300u);
  EXPECT_TRUE(ra.best.position_m == rb.best.position_m);  // same seed, same samples
  for (const auto& e : ra.evaluated)
    EXPECT_LE((e.view.position_m - f.initial[0].position_m).cwiseAbs().maxCoeff(), 0.5 + 1e-12);
  EXPECT_GT(ra.best_score, f.scores[0]);
  EXPECT_LT((ra.best.position_m - f.bowl.peak).norm(), 0.2);
}

TEST(NoneOptimizer, ReturnsTheBestInitialView) {
  Fixture f;
  auto opt = test::makeOptimizer(f.ctx, "none", f.bowl, f.open);
  const auto r = opt->optimize(f.initial, {1.0, 3.0});
  EXPECT_EQ(r.seed_index, 1);
  EXPECT_EQ(r.evaluations, 0u);
  EXPECT_TRUE(r.best.position_m == f.initial[1].position_m);
}

TEST(ViewSphere, EvenViewsOnTheDomeLookingAtTheTarget) {
  Fixture f;
  auto init = test::makeInitializer(f.ctx, "view_sphere",
                                    "{n: 200, radius_m: 0.7, min_elevation_deg: 0, max_elevation_deg: 90}");
  const auto views = init->initialViews();
  ASSERT_EQ(views.size(), 200u);
  const Eigen::Vector3d c(0, 0, 1.0);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : views) {
    EXPECT_NEAR((v.position_m - c).norm(), 0.7, 1e-9);
    EXPECT_GE(v.position_m.z(), c.z() - 1e-9);
    EXPECT_TRUE(v.forward().isApprox((c - v.position_m).normalized(), 1e-9));  // looks at the centre
    mean += (v.position_m - c) / 200.0;
  }
  // Evenly spread over the hemisphere: the centroid of a uniform hemisphere lies at r/2 height.
  EXPECT_NEAR(mean.head<2>().norm(), 0.0, 0.02);
  EXPECT_NEAR(mean.z(), 0.35, 0.02);
}

TEST(RandomShell, WithinTheShellAndReproducible) {
  Fixture f;
  const std::string yaml =
      "{n: 100, min_radius_m: 0.6, max_radius_m: 0.9, min_elevation_deg: 10, max_elevation_deg: 50}";
  const auto a = test::makeInitializer(f.ctx, "random_shell", yaml)->initialViews();
  const auto b = test::makeInitializer(f.ctx, "random_shell", yaml)->initialViews();
  ASSERT_EQ(a.size(), 100u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector3d d = a[i].position_m - Eigen::Vector3d(0, 0, 1.0);
    EXPECT_GE(d.norm(), 0.6 - 1e-9);
    EXPECT_LE(d.norm(), 0.9 + 1e-9);
    const double elev = rad2deg(std::asin(d.z() / d.norm()));
    EXPECT_GE(elev, 10 - 1e-6);
    EXPECT_LE(elev, 50 + 1e-6);
    EXPECT_TRUE(a[i].position_m == b[i].position_m);
  }
  f.spec.seed = 99;
  f.remake();
  const auto c = test::makeInitializer(f.ctx, "random_shell", yaml)->initialViews();
  EXPECT_FALSE(c[0].position_m == a[0].position_m);
}

TEST(StraightLine, BlockedWithAStatus) {
  Fixture f;
  auto p = test::makePathPlanner(f.ctx, "straight_line", f.open);
  const View a({0, 0, 1}, 0, 0), b({2, 0, 1}, 0, 0);
  const auto ok = p->plan({a, b, -1});
  ASSERT_EQ(ok.status, PlanStatus::Success);
  EXPECT_NEAR(ok.length_m, 2.0, 1e-12);
  f.open.blocked = Box3d(Eigen::Vector3d(0.9, -0.1, 0.9), Eigen::Vector3d(1.1, 0.1, 1.1));
  EXPECT_EQ(p->plan({a, b, -1}).status, PlanStatus::Blocked);
}

TEST(OmplPlanner, EveryPlannerGoesAroundAnObstacle) {
  for (const char* planner : {"rrt", "rrt_connect", "rrt_star", "prm_star", "bit_star", "informed_rrt_star"}) {
    SCOPED_TRACE(planner);
    Fixture f;
    f.spec.workspace = Box3d(Eigen::Vector3d(-1, -1, 0.3), Eigen::Vector3d(3, 1, 2));
    f.remake();
    f.open.blocked =
        Box3d(Eigen::Vector3d(0.8, -1, 0.3), Eigen::Vector3d(1.2, 0.6, 2));  // a wall with a gap at y > 0.6
    auto p = test::makePathPlanner(f.ctx, "ompl", f.open, std::string("{planner: ") + planner + ", time_limit_s: 1.0}");
    const View a({0, 0, 1}, 0, 0.3), b({2, 0, 1}, 1.0, 0.3);
    const PlanResult r = p->plan({a, b, -1});
    ASSERT_EQ(r.status, PlanStatus::Success) << r.message;
    EXPECT_TRUE(r.waypoints.back().position_m.isApprox(b.position_m));
    Eigen::Vector3d prev = a.position_m;
    for (const auto& w : r.waypoints) {
      EXPECT_TRUE(f.open.isSegmentFree(prev, w.position_m));
      prev = w.position_m;
    }
    EXPECT_GT(r.length_m, 2.0 * std::hypot(1.0, 0.6) - 1e-6);  // around the wall's end (y > 0.6), not through it
  }
}

TEST(FclChecker, ShapesAgainstAnOccupiedCell) {
  WorldModel map;
  map.setCell({0.5125, 0.5125, 1.0125}, 0.9);
  map.finishEdits();
  const PlanningContext ctx = test::makeContext(map);
  auto sphere = test::makeCollisionChecker(ctx, "fcl", "{shape: sphere, radius_m: 0.1}");
  EXPECT_FALSE(sphere->isFree({0.5125, 0.5125, 1.0125}));
  EXPECT_FALSE(sphere->isFree({0.5125 + 0.1, 0.5125, 1.0125}));  // 0.1 from the centre: the cell's face at 0.0875
  EXPECT_TRUE(sphere->isFree({0.5125 + 0.14, 0.5125, 1.0125}));
  auto flat = test::makeCollisionChecker(ctx, "fcl", "{shape: box, box_size_m: [0.6, 0.6, 0.05]}");
  EXPECT_FALSE(flat->isFree({0.5125 + 0.25, 0.5125, 1.0125}));  // the wide box reaches it
  EXPECT_TRUE(flat->isFree({0.5125, 0.5125, 1.0125 + 0.1}));    // but is thin
  // Segments: continuous (swept sphere) and discrete agree on a segment through the cell.
  auto discrete = test::makeCollisionChecker(ctx, "fcl", "{shape: sphere, radius_m: 0.1, segment_check: discrete}");
  const Eigen::Vector3d a(0.0, 0.5125, 1.0125), b(1.0, 0.5125, 1.0125);
  EXPECT_FALSE(sphere->isSegmentFree(a, b));
  EXPECT_FALSE(discrete->isSegmentFree(a, b));
  EXPECT_TRUE(sphere->isSegmentFree(a + Eigen::Vector3d(0, 0.3, 0), b + Eigen::Vector3d(0, 0.3, 0)));
  auto cautious = test::makeCollisionChecker(ctx, "fcl", "{unknown_is_occupied: true}");
  EXPECT_FALSE(cautious->isFree({-1, -1, 1}));
}
