#include <filesystem>
#include <numeric>

#include <gtest/gtest.h>

#include "test_support.hpp"
#include "vantage/roles/executor.hpp"
#include "vantage/roles/modeler.hpp"
#include "vantage/sim/scene.hpp"

using namespace vantage;

namespace {
double mean(const std::vector<CloudRegistration>& r, bool refined) {
  double s = 0;
  for (const auto& x : r) s += refined ? x.refined_error_m : x.prior_error_m;
  return s / double(r.size());
}
}  // namespace

// Clouds captured around the cage's cereal box under centimetre-level positioning noise: ICP
// refinement must lower the pose error below the prior's.
TEST(PoseIcp, LowersTheRegistrationErrorBelowThePosePrior) {
  WorldModel map;
  sim::Scene scene = sim::makeBuiltinScene("thesis_validation");
  MissionContext ctx = test::makeContext(map);
  ctx.scene = &scene;
  ctx.uav.start = View({0.6, 0, 1.3}, kPi, deg2rad(30.5));
  auto ex = test::makePlugin<Executor>(Role::Executor, "sim_uav", ctx,
                                       "{positioning: custom, position_sigma_m: 0.01, yaw_sigma_deg: 0.5, "
                                       "help_clouds: false, pixel_step: 2}");
  std::vector<Capture> captures;
  for (int i = 0; i < 12; ++i) {
    const double a = 2 * kPi * i / 12;
    const View v({0.54 * std::cos(a), 0.54 * std::sin(a), 1.31}, a + kPi, deg2rad(30.5));
    auto r = ex->execute({v}, i);
    captures.push_back(r.captures.back());
  }
  const std::string dir = test::tempDir("model");
  auto gicp = test::makePlugin<Modeler>(Role::Modeler, "pose_icp", ctx);
  const ModelResult m = gicp->build(captures, dir);
  ASSERT_EQ(m.status, ModelResult::Status::Success) << m.message;
  ASSERT_EQ(m.registrations.size(), 12u);
  const double prior = mean(m.registrations, false), refined = mean(m.registrations, true);
  EXPECT_GT(prior, 0.008);  // E|e| for 1 cm per axis is 1.6 cm
  EXPECT_LT(refined, 0.7 * prior) << "prior " << prior << " refined " << refined;
  EXPECT_TRUE(std::filesystem::exists(dir + "/model.ply"));
  EXPECT_GT(m.points_world.size(), 1000u);
  for (const auto& p : m.points_world) ASSERT_TRUE(ctx.target.contains(p.cast<double>()));
  // The prior alone keeps the errors as they were.
  auto none = test::makePlugin<Modeler>(Role::Modeler, "pose_icp", ctx, "{method: none}");
  const ModelResult n = none->build(captures, "");
  EXPECT_NEAR(mean(n.registrations, true), mean(n.registrations, false), 1e-3);
}
