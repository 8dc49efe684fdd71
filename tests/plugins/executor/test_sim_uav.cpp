#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"
#include "vantage/roles/executor.hpp"
#include "vantage/sim/scene.hpp"

using namespace vantage;

namespace {
struct SimFixture {
  WorldModel map;
  sim::Scene scene = sim::makeBuiltinScene("thesis_validation");
  PlanningContext ctx = [this] {
    test::ContextSpec spec;
    spec.uav.start = View({1, 0, 1.3}, kPi, deg2rad(30));
    spec.uav.max_speed_mps = 0.5;
    spec.uav.max_yaw_rate_radps = deg2rad(30);
    return spec.make(map);
  }();
};
}  // namespace

TEST(SimUav, FlightTimeFollowsSpeedAndYawRate) {
  SimFixture f;
  auto ex = test::makeExecutor(f.ctx, "sim_uav", &f.scene, "{positioning: none, pixel_step: 8}");
  // 1 m at 0.5 m/s = 2 s; then a 90 deg turn in place at 30 deg/s = 3 s.
  const View a({0, 1, 1.3}, kPi, deg2rad(30));
  View b = a;
  b.yaw_rad = -kPi / 2;
  const double leg = std::sqrt(2.0);
  const ExecutionResult r = ex->execute({a, b}, 0);
  EXPECT_NEAR(r.flight_time_s, leg / 0.5 + 3.0, 1e-9);
  EXPECT_NEAR(r.path_length_m, leg, 1e-9);
  ASSERT_EQ(r.captures.size(), 2u);
  EXPECT_EQ(r.captures[0].kind, CaptureKind::Help);
  EXPECT_EQ(r.captures[1].kind, CaptureKind::Main);
  EXPECT_FALSE(r.captures[1].points_camera.empty());
  EXPECT_TRUE(ex->currentView().position_m.isApprox(b.position_m));
}

TEST(SimUav, PositioningErrorHasTheConfiguredSpread) {
  SimFixture f;
  auto ex = test::makeExecutor(f.ctx, "sim_uav", &f.scene,
                               "{positioning: custom, position_sigma_m: 0.02, yaw_sigma_deg: 2, "
                               "help_clouds: false, pixel_step: 64}");
  double sq = 0, yaw_sq = 0;
  const int n = 400;
  for (int i = 0; i < n; ++i) {
    const View goal({std::cos(i * 0.1), std::sin(i * 0.1), 1.3}, i * 0.1 + kPi, deg2rad(30));
    const ExecutionResult r = ex->execute({goal}, i);
    const Capture& c = r.captures.back();
    ASSERT_EQ(r.true_poses.size(), r.captures.size());
    const Pose& truth = r.true_poses.back();
    // The UAV believes it is at the goal; the truth differs by the drawn error.
    EXPECT_TRUE(c.T_world_camera_estimated.translation().isApprox(goal.position_m));
    sq += (truth.translation() - goal.position_m).squaredNorm();
    const Eigen::Vector3d fe = c.T_world_camera_estimated.linear().col(2), ft = truth.linear().col(2);
    const double dyaw = std::atan2(ft.y(), ft.x()) - std::atan2(fe.y(), fe.x());
    yaw_sq += std::pow(wrapAngle(dyaw), 2);
  }
  EXPECT_NEAR(std::sqrt(sq / (3 * n)), 0.02, 0.002);      // per-axis sigma
  EXPECT_NEAR(rad2deg(std::sqrt(yaw_sq / n)), 2.0, 0.2);  // yaw sigma
}

TEST(SimUav, SameSeedSameClouds) {
  SimFixture f;
  auto a = test::makeExecutor(f.ctx, "sim_uav", &f.scene, "{pixel_step: 16}");
  auto b = test::makeExecutor(f.ctx, "sim_uav", &f.scene, "{pixel_step: 16}");
  const View goal({0, -0.6, 1.3}, kPi / 2, deg2rad(30));
  const auto ra = a->execute({goal}, 0), rb = b->execute({goal}, 0);
  ASSERT_EQ(ra.captures.back().points_camera.size(), rb.captures.back().points_camera.size());
  EXPECT_TRUE(ra.true_poses.back().isApprox(rb.true_poses.back()));
  EXPECT_EQ(ra.captures.back().points_camera[10], rb.captures.back().points_camera[10]);
}
