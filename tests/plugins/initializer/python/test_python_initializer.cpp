// The python initializer: views from a Python function of the world, checked against the same
// rule computed here, with what the plugin hands over, the seed, and its errors.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "vantage/config.hpp"
#include "vantage/errors.hpp"
#include "vantage/mission.hpp"
#include "vantage/roles/initializer.hpp"

using namespace vantage;

namespace {
const std::string kModules = test::sourcePath("tests/plugins/initializer/python");

std::string pythonInit(const std::string& function) {
  return "{module: ring_views, function: " + function + ", path: '" + kModules + "'}";
}

}  // namespace

TEST(PythonInitializer, ARingRuleGivesTheViewsComputedHere) {
  WorldModel map;
  test::ContextSpec spec;
  spec.target = TargetVolume({{0.5, -0.25, 1.2}, 0.1, 0.2}, 1.5, TargetVolume::Shape::Cube);
  const PlanningContext ctx = spec.make(map);
  const auto views = test::makeInitializer(ctx, "python", pythonInit("views"))->initialViews();
  ASSERT_EQ(views.size(), 8u);
  for (int i = 0; i < 8; ++i) {
    const double a = 2 * kPi * i / 8;
    const View& v = views[std::size_t(i)];
    EXPECT_NEAR((v.position_m - Eigen::Vector3d(0.5 + std::cos(a), -0.25 + std::sin(a), 1.2)).norm(), 0, 1e-12) << i;
    // Facing the centre: the optical axis points from the view at the target centre.
    EXPECT_NEAR((v.forward() - (Eigen::Vector3d(0.5, -0.25, 1.2) - v.position_m).normalized()).norm(), 0, 1e-12) << i;
    EXPECT_EQ(v.tilt_rad, 0.0);
  }
}

TEST(PythonInitializer, TheFunctionSeesTheStartTheUavAndItsOwnSeed) {
  WorldModel map;
  test::ContextSpec spec;
  spec.uav.start = View({2.5, -1, 0.4}, 0, 0);
  spec.uav.radius_m = 0.35;
  const PlanningContext ctx = spec.make(map);
  auto init = test::makeInitializer(ctx, "python", pythonInit("echo"));
  const View v = init->initialViews().at(0);
  EXPECT_EQ(v.position_m, Eigen::Vector3d(2.5, -1, 0.4));
  EXPECT_DOUBLE_EQ(v.yaw_rad, 0.35);
  EXPECT_DOUBLE_EQ(v.tilt_rad, double(ctx.seedFor(*init) % 1000));

  // Same seed, same views; another seed, others.
  const auto a = test::makeInitializer(ctx, "python", pythonInit("random_ring"))->initialViews();
  const auto b = test::makeInitializer(ctx, "python", pythonInit("random_ring"))->initialViews();
  spec.seed = 8;
  const PlanningContext other = spec.make(map);
  const auto c = test::makeInitializer(other, "python", pythonInit("random_ring"))->initialViews();
  EXPECT_EQ(a[3].position_m, b[3].position_m);
  EXPECT_GT((a[3].position_m - c[3].position_m).norm(), 1e-6);
}

TEST(PythonInitializer, AWrongResultOrARaiseIsAnErrorNamingTheFunction) {
  WorldModel map;
  const PlanningContext ctx = test::ContextSpec().make(map);
  const std::string shape =
      test::errorOf([&] { test::makeInitializer(ctx, "python", pythonInit("wrong_shape"))->initialViews(); });
  EXPECT_NE(shape.find("python initializer: ring_views.wrong_shape returned"), std::string::npos) << shape;
  EXPECT_NE(shape.find("expected an (N, 5) array of views"), std::string::npos) << shape;
  const std::string nan =
      test::errorOf([&] { test::makeInitializer(ctx, "python", pythonInit("not_finite"))->initialViews(); });
  EXPECT_NE(nan.find("gave view 0 a non-finite value in column 2"), std::string::npos) << nan;
  const std::string raised =
      test::errorOf([&] { test::makeInitializer(ctx, "python", pythonInit("raises"))->initialViews(); });
  EXPECT_NE(raised.find("ring_views.raises raised:\nTraceback (most recent call last):"), std::string::npos) << raised;
  EXPECT_NE(raised.find("RuntimeError: no views for a target at [0.0, 0.0, 1.0]"), std::string::npos) << raised;
  const std::string missing = test::errorOf([&] { test::makeInitializer(ctx, "python", pythonInit("no_such")); });
  EXPECT_NE(missing.find("has no function 'no_such'"), std::string::npos) << missing;
}

TEST(PythonInitializer, AMissionFliesFromThePythonViews) {
  const std::string dir = test::tempDir("python_initializer");
  const std::string yaml = test::quickMissionYaml("py_init", 2) +
                           "initializer: {type: python, module: ring_views, path: '" + kModules + "'}\n";
  const MissionConfig cfg = parseConfig(yaml, "py_init.yaml", test::registry());
  RunOptions opt;
  opt.out_dir = dir + "/run";
  const MissionSummary s = runMission(cfg, test::registry(), opt);
  EXPECT_EQ(s.status, MissionStatus::Success) << s.reason;
  ASSERT_EQ(s.iterations.size(), 2u);
  EXPECT_LT(s.unknown_cells_final, s.unknown_cells_initial);
  // The first chosen view grew from one of the 8 ring views (seed_index in 0..7).
  EXPECT_GE(s.iterations[0].seed_index, 0);
  EXPECT_LT(s.iterations[0].seed_index, 8);
}
