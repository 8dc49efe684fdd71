#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "test_support.hpp"
#include "vantage/config.hpp"
#include "vantage/errors.hpp"
#include "vantage/mission.hpp"
#include "vantage/roles/look_at.hpp"
#include "vantage/roles/scorer.hpp"

using namespace vantage;

namespace {
const std::string kModules = test::sourcePath("tests/plugins/scorer/python");

std::string pythonScorer(const std::string& function, const std::string& module = "numpy_gaussian") {
  return "{module: " + module + ", function: " + function + ", path: '" + kModules + "'}";
}

// Cells of the default test target (0.3 m cube at (0, 0, 1)) set to values OctoMap updates give.
WorldModel observedMap() {
  WorldModel map;
  std::mt19937_64 rng(11);
  const double values[] = {0.4, 0.3077, 0.7, 0.8448, 0.518, 0.1192, 0.971};
  std::uniform_int_distribution<int> pick(-3, 6);
  for (double x = -0.1625; x < 0.17; x += 0.025)
    for (double y = -0.1625; y < 0.17; y += 0.025)
      for (double z = 0.8375; z < 1.17; z += 0.025)
        if (const int i = pick(rng); i >= 0) map.setCell({x, y, z}, values[i]);
  map.finishEdits();
  return map;
}

std::vector<View> ring(int n) {
  std::vector<View> v;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * kPi * i / n, r = 0.8 + 0.6 * (i % 5) / 4.0, h = 0.6 + 0.9 * (i % 7) / 6.0;
    v.push_back(lookAt({r * std::cos(t), r * std::sin(t), h}, {0, 0, 1.0}));
  }
  return v;
}

}  // namespace

TEST(PythonScorer, NumpyGaussianGivesTheCxxScoresTo1e9) {
  const WorldModel map = observedMap();
  const PlanningContext ctx = test::ContextSpec().make(map);
  auto py = test::makeScorer(ctx, "python", pythonScorer("score"));
  auto cxx = test::makeScorer(ctx, "gaussian");
  const std::vector<View> views = ring(1000);
  std::vector<double> a(views.size()), b(views.size());
  py->scoreBatch(views, a);
  cxx->scoreBatch(views, b);
  int seen = 0;
  for (std::size_t i = 0; i < views.size(); ++i) {
    EXPECT_NEAR(a[i], b[i], 1e-9 * std::max(1.0, b[i])) << "view " << i;
    seen += b[i] > 0;
  }
  EXPECT_GT(seen, 900);  // the ring looks at the target: nearly every view scores
}

TEST(PythonScorer, UnknownCountMatchesAHandCount) {
  // One ray along +x through 4 target cells (as tests/plugins/scorer/test_gaussian.cpp), one
  // of them observed: 3 unknown.
  WorldModel map;
  map.setCell({1.0375, 0.0125, 1.0125}, 0.4);
  map.finishEdits();
  test::ContextSpec spec;
  spec.camera = CameraModel::fromFov(10, 10, 1, 1, 0.1, 3.0);
  spec.camera.ray_step_px = 1;
  spec.target = TargetVolume({{1.05, 0, 1.0}, 0.05, 0.1}, 1.0, TargetVolume::Shape::PerAxis);
  const PlanningContext ctx = spec.make(map);
  auto s = test::makeScorer(ctx, "python", pythonScorer("count_unknown"));
  EXPECT_DOUBLE_EQ(s->score(View({0.0, 0.0125, 1.0125}, 0.0, 0.0)), 3.0);
  EXPECT_DOUBLE_EQ(s->score(View({0.0, 0.0125, 1.0125}, kPi, 0.0)), 0.0);  // looking away
}

TEST(PythonScorer, ABadResultIsAnErrorNamingTheFunction) {
  const WorldModel map = observedMap();
  const PlanningContext ctx = test::ContextSpec().make(map);
  std::vector<double> s(3);
  auto wrong = test::makeScorer(ctx, "python", pythonScorer("wrong_length"));
  EXPECT_EQ(test::errorOf([&] { wrong->scoreBatch(ring(3), s); }),
            "python scorer: numpy_gaussian.wrong_length returned array([0., 0., 0., 0.]); expected 3 scores, one per "
            "view (a 1-D array of numbers)");
  auto negative = test::makeScorer(ctx, "python", pythonScorer("negative"));
  EXPECT_EQ(test::errorOf([&] { negative->scoreBatch(ring(3), s); }),
            "python scorer: numpy_gaussian.negative gave view 0 the score -1.000000; scores are finite and >= 0");
}

TEST(PythonScorer, AMissingModuleOrFunctionIsReportedWhenConfigured) {
  const WorldModel map;
  const PlanningContext ctx = test::ContextSpec().make(map);
  const std::string missing =
      test::errorOf([&] { test::makeScorer(ctx, "python", pythonScorer("score", "no_such_gain")); });
  EXPECT_NE(missing.find("python scorer: cannot import 'no_such_gain' (searched first in " + kModules + ")"),
            std::string::npos)
      << missing;
  EXPECT_NE(missing.find("ModuleNotFoundError: No module named 'no_such_gain'"), std::string::npos) << missing;
  const std::string no_function = test::errorOf([&] { test::makeScorer(ctx, "python", pythonScorer("scor")); });
  EXPECT_NE(no_function.find("has no function 'scor'"), std::string::npos) << no_function;
  const std::string no_module = test::errorOf([&] { test::makeScorer(ctx, "python", "{}"); });
  EXPECT_NE(no_module.find("module names a Python module"), std::string::npos) << no_module;
}

TEST(PythonScorer, AGainThatRaisesStopsTheMissionWithItsTracebackAndKeepsWhatWasWritten) {
  const std::string dir = test::tempDir("python_raises");
  const std::string yaml =
      test::quickMissionYaml("raises", 3) + "scorer: {type: python, module: raising_gain, path: '" + kModules + "'}\n";
  const MissionConfig cfg = parseConfig(yaml, "raises.yaml", test::registry());
  RunOptions opt;
  opt.out_dir = dir + "/run";
  const std::string err = test::errorOf([&] { runMission(cfg, test::registry(), opt); });
  EXPECT_NE(err.find("python scorer: raising_gain.score raised:\nTraceback (most recent call last):"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("raising_gain.py\", line 8, in check_map"), std::string::npos) << err;
  EXPECT_NE(err.find("ValueError: this gain only knows unknown cells, got "), std::string::npos) << err;
  // The first view was planned and flown before the map held observed cells: it is on record.
  std::ifstream in(opt.out_dir + "/summary.json");
  ASSERT_TRUE(in) << "no summary.json";
  const auto summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["status"], "failed");
  EXPECT_NE(summary["reason"].get<std::string>().find("ValueError"), std::string::npos);
  std::ifstream iters(opt.out_dir + "/iterations.csv");
  std::string header, row, extra;
  ASSERT_TRUE(std::getline(iters, header));
  EXPECT_TRUE(std::getline(iters, row)) << "the first view's row is missing";
  EXPECT_FALSE(std::getline(iters, extra)) << "a second view was recorded: " << extra;
  for (const auto& f : std::filesystem::directory_iterator(opt.out_dir))
    EXPECT_EQ(f.path().string().find(".tmp"), std::string::npos) << "half-written " << f.path();
}
