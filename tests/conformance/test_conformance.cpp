// One conformance suite per role; every plugin of that role found in the build runs it.
#include <gtest/gtest.h>

#include "test_support.hpp"
#include "vantage/capture_log.hpp"
#include "vantage/roles/collision_checker.hpp"
#include "vantage/roles/executor.hpp"
#include "vantage/roles/initializer.hpp"
#include "vantage/roles/modeler.hpp"
#include "vantage/roles/optimizer.hpp"
#include "vantage/roles/path_planner.hpp"
#include "vantage/roles/scorer.hpp"
#include "vantage/sim/scene.hpp"

using namespace vantage;

namespace {
std::vector<std::string> namesOf(Role role) {
  std::vector<std::string> n;
  for (const auto* p : test::registry().plugins(role)) n.push_back(p->name);
  return n;
}

// A planning context with the default plugins of the other roles, over the validation scene.
struct World {
  WorldModel map;
  sim::Scene scene = sim::makeBuiltinScene("thesis_validation");
  PlanningContext ctx = [this] {
    test::ContextSpec spec;
    spec.workspace = scene.workspace;
    spec.uav.start = View({1.5, 0, 1.3}, kPi, deg2rad(30));
    return spec.make(map);
  }();
  std::shared_ptr<CollisionChecker> collision = test::makeCollisionChecker(ctx, "octomap_clearance");
  std::shared_ptr<Scorer> scorer = test::makeScorer(ctx, "gaussian");
  std::shared_ptr<Executor> executor = test::makeExecutor(ctx, "sim_uav", &scene, "{pixel_step: 4}");
  World() { ctx.setInitialViews(test::makeInitializer(ctx, "circular", "{n: 8}")->initialViews()); }
};

std::string schemaDefaultsAreValid(Role role, const std::string& name) {
  const auto& info = test::registry().find(role, name);
  for (const auto& s : info.schema.specs()) {
    if (s.doc.empty()) return s.name + " has no doc";
    if (s.default_value && !s.check(*s.default_value).empty()) return s.name + " default violates " + s.constraint();
  }
  return "";
}

std::string nameOf(const ::testing::TestParamInfo<std::string>& i) { return i.param; }
}  // namespace

#define VANTAGE_CONFORMANCE_SUITE(SUITE, ROLE)                                                                  \
  class SUITE : public ::testing::TestWithParam<std::string> {}; /* NOLINT(bugprone-macro-parentheses) */       \
  TEST_P(SUITE, DeclaresDocumentedValidParameters) { EXPECT_EQ(schemaDefaultsAreValid(ROLE, GetParam()), ""); } \
  INSTANTIATE_TEST_SUITE_P(All, SUITE, ::testing::ValuesIn(namesOf(ROLE)), nameOf)

VANTAGE_CONFORMANCE_SUITE(InitializerConformance, Role::Initializer);
TEST_P(InitializerConformance, ProducesFiniteViewsInsideTheWorkspace) {
  World w;
  auto init = test::makeInitializer(w.ctx, GetParam(), test::withRequired(Role::Initializer, GetParam()));
  const auto a = init->initialViews();
  ASSERT_FALSE(a.empty());
  for (const auto& v : a) {
    EXPECT_TRUE(v.position_m.allFinite());
    EXPECT_TRUE(std::isfinite(v.yaw_rad) && std::isfinite(v.tilt_rad));
  }
  const auto b =
      test::makeInitializer(w.ctx, GetParam(), test::withRequired(Role::Initializer, GetParam()))->initialViews();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a[i].position_m.isApprox(b[i].position_m));  // same seed
}

VANTAGE_CONFORMANCE_SUITE(ScorerConformance, Role::Scorer);
TEST_P(ScorerConformance, ScoresAreNonNegativeDeterministicAndSeeTheTarget) {
  World w;
  // One main cloud in the map, so that gains built on observed surfaces (rear side, proximity,
  // area factor) have something to see.
  const auto first = w.executor->execute({w.ctx.initialViews()[0]}, 0).captures.back();
  w.map.insertCloud(toWorld(first.points_camera, first.T_world_camera_estimated),
                    first.T_world_camera_estimated.translation(), 2);
  auto s = test::makeScorer(w.ctx, GetParam(), test::withRequired(Role::Scorer, GetParam()));
  std::vector<View> views = w.ctx.initialViews();
  views.emplace_back(Eigen::Vector3d(0, 0, 2.9), 0, -deg2rad(60));  // looking up, away from the target
  std::vector<double> a(views.size()), b(views.size());
  s->scoreBatch(views, a);
  s->scoreBatch(views, b);
  EXPECT_EQ(a, b);
  for (std::size_t i = 0; i < views.size(); ++i) EXPECT_GE(a[i], 0.0);
  EXPECT_GT(*std::max_element(a.begin(), a.end() - 1), a.back()) << "the best view of the target beats looking away";
  EXPECT_TRUE(s->score(views[0]) == a[0]);
}

VANTAGE_CONFORMANCE_SUITE(OptimizerConformance, Role::Optimizer);
TEST_P(OptimizerConformance, NeverWorseThanTheBestInitialView) {
  World w;
  auto opt = test::makeOptimizer(w.ctx, GetParam(), *w.scorer, *w.collision,
                                 GetParam() == "exhaustive_grid" ? "{n: 3}" : "{}");
  std::vector<double> scores(w.ctx.initialViews().size());
  w.scorer->scoreBatch(w.ctx.initialViews(), scores);
  const auto r = opt->optimize(w.ctx.initialViews(), scores);
  ASSERT_EQ(r.status, OptimizerStatus::Success) << r.message;
  EXPECT_GE(r.best_score, *std::max_element(scores.begin(), scores.end()) - 1e-9);
  EXPECT_TRUE(w.collision->isFree(r.best.position_m));
  EXPECT_GE(r.seed_index, 0);
  EXPECT_NEAR(w.scorer->score(r.best), r.best_score, 1e-9 * std::max(1.0, r.best_score));
}

VANTAGE_CONFORMANCE_SUITE(PathPlannerConformance, Role::PathPlanner);
TEST_P(PathPlannerConformance, EndsAtTheGoalOnAFreePath) {
  World w;
  auto p = test::makePathPlanner(w.ctx, GetParam(), *w.collision);
  const View goal = w.ctx.initialViews()[4];
  const PlanResult r = p->plan({w.ctx.uav().start, goal, 4});
  ASSERT_EQ(r.status, PlanStatus::Success) << r.message;
  ASSERT_FALSE(r.waypoints.empty());
  EXPECT_TRUE(r.waypoints.back().position_m.isApprox(goal.position_m));
  Eigen::Vector3d prev = w.ctx.uav().start.position_m;
  for (const auto& wp : r.waypoints) {
    EXPECT_TRUE(w.collision->isSegmentFree(prev, wp.position_m));
    prev = wp.position_m;
  }
  EXPECT_NEAR(r.length_m, pathLength(w.ctx.uav().start, r.waypoints), 1e-9);
  // A goal inside the target is refused with a status, not an exception.
  w.map.setCell({0, 0, 1}, 0.95);
  w.map.finishEdits();
  EXPECT_NE(p->plan({w.ctx.uav().start, View({0, 0, 1}, 0, 0), -1}).status, PlanStatus::Success);
}

VANTAGE_CONFORMANCE_SUITE(CollisionCheckerConformance, Role::CollisionChecker);
TEST_P(CollisionCheckerConformance, RespectsWorkspaceAndObstacles) {
  World w;
  auto c = test::makeCollisionChecker(w.ctx, GetParam());
  EXPECT_TRUE(c->isFree({1.5, 1.5, 1.5}));
  EXPECT_FALSE(c->isFree({10, 0, 1}));
  w.map.setCell({1.5, 1.5, 1.5}, 0.95);
  w.map.finishEdits();
  EXPECT_FALSE(c->isFree({1.5, 1.5, 1.5}));
  EXPECT_FALSE(c->isSegmentFree({1.0, 1.5, 1.5}, {2.0, 1.5, 1.5}));
  EXPECT_TRUE(c->isSegmentFree({1.0, -1.5, 1.5}, {2.0, -1.5, 1.5}));
}

VANTAGE_CONFORMANCE_SUITE(ExecutorConformance, Role::Executor);
TEST_P(ExecutorConformance, CapturesAMainCloudAtTheLastWaypoint) {
  // The ros executor flies through a ROS master: tests/plugins/executor/ros holds its tests, with
  // a roscore and vantage ros-sim of their own.
  if (GetParam() == "ros") GTEST_SKIP() << "needs a ROS master; see tests/plugins/executor/ros/test_ros.cpp";
  World w;
  const std::vector<View> path = {w.ctx.initialViews()[0], w.ctx.initialViews()[1]};
  std::string params = "{}";
  if (GetParam() == "replay") {
    // A recording of exactly this flight, made by the simulator.
    const std::string dir = test::tempDir("conformance_replay");
    auto sim = test::makeExecutor(w.ctx, "sim_uav", &w.scene, "{positioning: none, pixel_step: 8}");
    const ExecutionResult rec = sim->execute(path, 0);
    writeCaptureLog(dir, rec.captures, std::vector<std::optional<Pose>>(rec.true_poses.begin(), rec.true_poses.end()));
    params = "{run: " + dir + "}";
  }
  auto e = test::makeExecutor(w.ctx, GetParam(), &w.scene, params);
  const auto r = e->execute(path, 0);
  ASSERT_EQ(r.status, ExecutionStatus::Success);
  ASSERT_FALSE(r.captures.empty());
  EXPECT_EQ(r.captures.back().kind, CaptureKind::Main);
  EXPECT_FALSE(r.captures.back().points_camera.empty());
  EXPECT_GT(r.flight_time_s, 0.0);
  EXPECT_TRUE(e->currentView().position_m.isApprox(w.ctx.initialViews()[1].position_m, 1e-6));
}

VANTAGE_CONFORMANCE_SUITE(ModelerConformance, Role::Modeler);
TEST_P(ModelerConformance, BuildsAModelInsideTheTargetAndReportsEveryCloud) {
  World w;
  std::vector<Capture> caps;
  for (int i = 0; i < 3; ++i) {
    auto r = w.executor->execute({w.ctx.initialViews()[i * 2]}, i);
    caps.push_back(r.captures.back());
  }
  auto m = test::makeModeler(w.ctx, GetParam());
  const std::string dir = test::tempDir("conformance_model");
  const ModelResult r = m->build(caps, dir);
  ASSERT_EQ(r.status, ModelStatus::Success) << r.message;
  EXPECT_EQ(r.registrations.size(), caps.size());
  EXPECT_FALSE(r.points_world.empty());
  for (const auto& p : r.points_world) ASSERT_TRUE(w.ctx.target().contains(p.cast<double>()));
  EXPECT_FALSE(r.model_file.empty());
  // No captures: a status, not a crash.
  EXPECT_EQ(m->build({}, dir).status, ModelStatus::Failed);
}
