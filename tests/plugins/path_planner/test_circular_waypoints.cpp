#include <gtest/gtest.h>

#include "test_support.hpp"
#include "vantage/roles/collision_checker.hpp"
#include "vantage/roles/path_planner.hpp"

using namespace vantage;

namespace {
class Blocker : public CollisionChecker {
 public:
  void configure(const PlanningContext&) override {}
  bool isFree(const Eigen::Vector3d& p) const override { return !blocked.contains(p); }
  bool isSegmentFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const override {
    for (int i = 0; i <= 100; ++i)
      if (!isFree(a + (b - a) * (i / 100.0))) return false;
    return true;
  }
  Box3d blocked;
};

std::vector<View> ring(int n) {
  std::vector<View> v;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    v.emplace_back(Eigen::Vector3d(std::cos(a), std::sin(a), 1.3), a + kPi, 0.5);
  }
  return v;
}
}  // namespace

TEST(CircularWaypoints, FollowsTheShorterArcThenTheGoal) {
  WorldModel map;
  PlanningContext ctx = test::makeContext(map);
  Blocker none;
  ctx.setInitialViews(ring(8));
  auto planner = test::makePathPlanner(ctx, "circular_waypoints", none);
  const View goal(Eigen::Vector3d(0.0, -0.8, 1.4), kPi / 2, 0.5);
  // From view 1 to the goal grown from view 6: 1 -> 0 -> 7 -> 6 (3 steps) beats 1 -> 2 ... -> 6.
  const PlanResult r = planner->plan({ctx.initialViews()[1], goal, 6});
  ASSERT_EQ(r.status, PlanStatus::Success) << r.message;
  ASSERT_EQ(r.waypoints.size(), 4u);
  EXPECT_TRUE(r.waypoints[0].position_m.isApprox(ctx.initialViews()[0].position_m));
  EXPECT_TRUE(r.waypoints[1].position_m.isApprox(ctx.initialViews()[7].position_m));
  EXPECT_TRUE(r.waypoints[2].position_m.isApprox(ctx.initialViews()[6].position_m));
  EXPECT_TRUE(r.waypoints[3].position_m.isApprox(goal.position_m));
  // Three chords of the 45-degree ring (2 sin 22.5 = 0.76537 each) and the last leg.
  const double chord = 2 * std::sin(kPi / 8);
  EXPECT_NEAR(r.length_m, 3 * chord + (goal.position_m - ctx.initialViews()[6].position_m).norm(), 1e-9);
  // Every circle waypoint faces the axis: the object stays in view.
  for (std::size_t i = 0; i + 1 < r.waypoints.size(); ++i)
    EXPECT_LT(r.waypoints[i].forward().head<2>().dot(-r.waypoints[i].position_m.head<2>().normalized()) - 1.0, 1e-9);
}

TEST(CircularWaypoints, SkipsOrFailsOnCollidingWaypoints) {
  WorldModel map;
  PlanningContext ctx = test::makeContext(map);
  Blocker blocker;
  blocker.blocked = Box3d(Eigen::Vector3d(0.9, -0.1, 1.2), Eigen::Vector3d(1.1, 0.1, 1.4));  // around view 0
  ctx.setInitialViews(ring(8));
  const View goal(Eigen::Vector3d(0.5, -0.5, 1.3), 0, 0.5);
  auto skip = test::makePathPlanner(ctx, "circular_waypoints", blocker, "{check_segments: false}");
  const PlanResult a = skip->plan({ctx.initialViews()[1], goal, 7});
  ASSERT_EQ(a.status, PlanStatus::Success);
  EXPECT_EQ(a.waypoints.size(), 2u);  // view 0 skipped: 7, goal
  auto fail = test::makePathPlanner(ctx, "circular_waypoints", blocker, "{on_collision: fail}");
  const PlanResult b = fail->plan({ctx.initialViews()[1], goal, 7});
  EXPECT_EQ(b.status, PlanStatus::Blocked);
  EXPECT_NE(b.message.find("circle waypoint 0 collides"), std::string::npos) << b.message;
  blocker.blocked =
      Box3d(goal.position_m - Eigen::Vector3d::Constant(0.05), goal.position_m + Eigen::Vector3d::Constant(0.05));
  EXPECT_EQ(skip->plan({ctx.initialViews()[1], goal, 7}).status, PlanStatus::InvalidGoal);
}
