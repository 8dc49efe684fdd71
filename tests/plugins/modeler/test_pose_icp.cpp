#include <gtest/gtest.h>

#include <filesystem>
#include <numeric>

#include "test_support.hpp"
#include "vantage/roles/executor.hpp"
#include "vantage/roles/modeler.hpp"
#include "vantage/sim/scene.hpp"

using namespace vantage;

namespace {
// Mean camera position error over the clouds: of the refined poses, or of the pose priors.
double mean(const ModelResult& m, const std::vector<Capture>& captures, const std::vector<Pose>& truth, bool refined) {
  double s = 0;
  for (const auto& r : m.registrations) {
    const Pose& T = refined ? r.T_world_camera_refined : captures[std::size_t(r.index)].T_world_camera_estimated;
    s += (T.translation() - truth[std::size_t(r.index)].translation()).norm();
  }
  return s / double(m.registrations.size());
}
}  // namespace

// Clouds captured around the validation cylinder under centimetre-level positioning noise: ICP
// refinement must lower the pose error below the prior's.
TEST(PoseIcp, LowersTheRegistrationErrorBelowThePosePrior) {
  WorldModel map;
  sim::Scene scene = sim::makeBuiltinScene("thesis_validation");
  test::ContextSpec spec;
  spec.uav.start = View({0.6, 0, 1.3}, kPi, deg2rad(30.5));
  const PlanningContext ctx = spec.make(map);
  auto ex = test::makeExecutor(ctx, "sim_uav", &scene,
                               "{positioning: custom, position_sigma_m: 0.01, yaw_sigma_deg: 0.5, "
                               "help_clouds: false, pixel_step: 2}");
  std::vector<Capture> captures;
  std::vector<Pose> truth;
  for (int i = 0; i < 12; ++i) {
    const double a = 2 * kPi * i / 12;
    const View v({0.54 * std::cos(a), 0.54 * std::sin(a), 1.31}, a + kPi, deg2rad(30.5));
    auto r = ex->execute({v}, i);
    captures.push_back(r.captures.back());
    truth.push_back(r.true_poses.back());
  }
  const std::string dir = test::tempDir("model");
  auto gicp = test::makeModeler(ctx, "pose_icp");
  const ModelResult m = gicp->build(captures, dir);
  ASSERT_EQ(m.status, ModelStatus::Success) << m.message;
  ASSERT_EQ(m.registrations.size(), 12u);
  const double prior = mean(m, captures, truth, false), refined = mean(m, captures, truth, true);
  EXPECT_GT(prior, 0.008);  // E|e| for 1 cm per axis is 1.6 cm
  EXPECT_LT(refined, 0.7 * prior) << "prior " << prior << " refined " << refined;
  EXPECT_TRUE(std::filesystem::exists(dir + "/model.ply"));
  EXPECT_GT(m.points_world.size(), 1000u);
  for (const auto& p : m.points_world) ASSERT_TRUE(ctx.target().contains(p.cast<double>()));
  // The prior alone keeps the errors as they were.
  auto none = test::makeModeler(ctx, "pose_icp", "{method: none}");
  const ModelResult n = none->build(captures, "");
  EXPECT_NEAR(mean(n, captures, truth, true), mean(n, captures, truth, false), 1e-3);
}
