#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"
#include "vantage/roles/initializer.hpp"

using namespace vantage;

struct CircleCase {
  double r, h, alpha_deg, beta_deg, tau_deg;
};

class CircularGeometry : public ::testing::TestWithParam<CircleCase> {};

// Eq. 4.1-4.2 checked geometrically: from each generated view, the lower frustum edge
// (tau + alpha/2 - beta below the horizon) passes through the cylinder's near bottom edge and the
// upper edge (tau - alpha/2 + beta) through its far top edge.
TEST_P(CircularGeometry, FrustumEdgesTouchTheCylinder) {
  const CircleCase c = GetParam();
  WorldModel map;
  test::ContextSpec spec;
  spec.target = TargetVolume({{0.3, -0.2, 1.0}, c.r, c.h}, 1.5, TargetVolume::Shape::Cube);
  const PlanningContext ctx = spec.make(map);
  char yaml[200];
  std::snprintf(yaml, sizeof yaml, "{n: 8, alpha_deg: %g, beta_deg: %g, tau_deg: %g}", c.alpha_deg, c.beta_deg,
                c.tau_deg);
  auto init = test::makeInitializer(ctx, "circular", yaml);
  const auto views = init->initialViews();
  ASSERT_EQ(views.size(), 8u);
  const Eigen::Vector3d axis(0.3, -0.2, 0);
  const double base = 1.0 - c.h / 2, top = 1.0 + c.h / 2;
  const double half = deg2rad(c.alpha_deg / 2 - c.beta_deg), tau = deg2rad(c.tau_deg);
  for (const View& v : views) {
    Eigen::Vector3d to_axis = axis - v.position_m;
    to_axis.z() = 0;
    const double R = to_axis.norm();
    // Facing the axis, tilted by tau.
    EXPECT_NEAR(wrapAngle(std::atan2(to_axis.y(), to_axis.x()) - v.yaw_rad), 0.0, 1e-9);
    EXPECT_NEAR(v.tilt_rad, tau, 1e-12);
    const double lower = std::atan2(v.position_m.z() - base, R - c.r);  // depression to the near bottom edge
    const double upper = std::atan2(v.position_m.z() - top, R + c.r);   // depression to the far top edge
    EXPECT_NEAR(lower, tau + half, 1e-9);
    EXPECT_NEAR(upper, tau - half, 1e-9);
  }
  // Evenly spaced in azimuth: neighbours 45 deg apart.
  const Eigen::Vector3d a = views[0].position_m - Eigen::Vector3d(0.3, -0.2, views[0].position_m.z());
  const Eigen::Vector3d b = views[1].position_m - Eigen::Vector3d(0.3, -0.2, views[1].position_m.z());
  EXPECT_NEAR(std::acos(a.normalized().dot(b.normalized())), kPi / 4, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Thesis, CircularGeometry,
                         ::testing::Values(CircleCase{0.1, 0.2, 45, 10, 30.5}, CircleCase{0.0975, 0.28, 45, 10, 30.5},
                                           CircleCase{0.3, 0.1, 45, 5, 20}, CircleCase{0.05, 0.6, 60, 10, 40},
                                           CircleCase{0.2, 0.2, 45, 0, 25}));

TEST(Circular, ThesisNumbers) {
  // r = 0.1, h = 0.2, alpha 45, beta 10, tau 30.5: t- = tan 18, t+ = tan 43,
  // t- = tan 18 = 0.32491970, t+ = tan 43 = 0.93251509:
  // Z = 0.93251509 * (0.2 * 0.32491970 + 0.2) / (0.93251509 - 0.32491970) = 0.40668762,
  // R = 0.40668762 / 0.93251509 + 0.1 = 0.53611907.
  WorldModel map;
  const PlanningContext ctx = test::makeContext(map);
  auto init = test::makeInitializer(ctx, "circular");
  const auto v = init->initialViews();
  ASSERT_EQ(v.size(), 24u);
  EXPECT_NEAR(v[0].position_m.x(), 0.53611907, 1e-7);
  EXPECT_NEAR(v[0].position_m.z(), 0.9 + 0.40668762, 1e-7);
  EXPECT_NEAR(v[0].yaw_rad, kPi, 1e-12);
}
