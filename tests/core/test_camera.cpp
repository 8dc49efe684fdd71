#include <gtest/gtest.h>

#include <cmath>

#include "vantage/camera_model.hpp"
#include "vantage/geometry.hpp"

using namespace vantage;

TEST(CameraModel, PrimesensePreset) {
  const CameraModel c = CameraModel::primesense();
  // fx = 320 / tan(27 deg), fy = 240 / tan(22.5 deg).
  EXPECT_NEAR(c.fx, 628.0354, 1e-3);
  EXPECT_NEAR(c.fy, 579.4113, 1e-3);
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_NEAR(rad2deg(c.hfovRad()), 54.0, 1e-9);
  EXPECT_NEAR(rad2deg(c.vfovRad()), 45.0, 1e-9);
  EXPECT_DOUBLE_EQ(c.near_m, 0.35);
  EXPECT_DOUBLE_EQ(c.far_m, 3.0);
  EXPECT_EQ(c.validate(), "");
}

TEST(CameraModel, FrustumStandardForm) {
  const CameraModel c = CameraModel::primesense();
  const FrustumBounds b = c.frustumAt(2.0);
  EXPECT_NEAR(b.x_min, -2.0 * std::tan(deg2rad(27)), 1e-9);
  EXPECT_NEAR(b.x_max, 2.0 * std::tan(deg2rad(27)), 1e-9);
  EXPECT_NEAR(b.y_min, -2.0 * std::tan(deg2rad(22.5)), 1e-9);
  EXPECT_NEAR(b.y_max, 2.0 * std::tan(deg2rad(22.5)), 1e-9);
  // An off-centre principal point shifts the bounds: x in [-cx d/fx, (w - cx) d/fx].
  CameraModel o = c;
  o.cx = 300;
  const FrustumBounds s = o.frustumAt(1.0);
  EXPECT_NEAR(s.x_min, -300.0 / o.fx, 1e-12);
  EXPECT_NEAR(s.x_max, 340.0 / o.fx, 1e-12);
  EXPECT_TRUE(c.inFrustum({0, 0, 1}));
  EXPECT_FALSE(c.inFrustum({0, 0, 0.3}));  // nearer than near
  EXPECT_FALSE(c.inFrustum({0, 0, 3.2}));  // beyond far
  EXPECT_TRUE(c.inFrustum({0.5, 0, 1}));   // tan(27) = 0.5095
  EXPECT_FALSE(c.inFrustum({0.52, 0, 1}));
  EXPECT_FALSE(c.inFrustum({0, 0.42, 1}));  // tan(22.5) = 0.4142
}

TEST(CameraModel, SubsampledRays) {
  CameraModel c = CameraModel::primesense();
  c.ray_step_px = 10;
  const auto rays = c.subsampledRays();
  ASSERT_EQ(rays.size(), 64u * 48u);
  // First ray through the centre of the first 10 x 10 block, pixel (5, 5).
  EXPECT_NEAR(rays[0].x(), (5 - 320) / c.fx, 1e-12);
  EXPECT_NEAR(rays[0].y(), (5 - 240) / c.fy, 1e-12);
  EXPECT_DOUBLE_EQ(rays[0].z(), 1.0);
  // Symmetric image: the last ray mirrors the first.
  EXPECT_NEAR(rays.back().x(), -rays[0].x(), 1e-12);
  EXPECT_NEAR(rays.back().y(), -rays[0].y(), 1e-12);
  c.fx = -1;
  EXPECT_EQ(c.validate(), "fx = -1. Violated constraint: fx > 0");
}

TEST(View, CameraFrame) {
  // Yaw 0, no tilt: the optical axis is world +x, image right is world -y, image down world -z.
  const Pose T = View({1, 2, 3}, 0.0, 0.0).T_world_camera();
  EXPECT_TRUE(T.linear().col(2).isApprox(Eigen::Vector3d(1, 0, 0)));
  EXPECT_TRUE(T.linear().col(0).isApprox(Eigen::Vector3d(0, -1, 0)));
  EXPECT_TRUE(T.linear().col(1).isApprox(Eigen::Vector3d(0, 0, -1)));
  EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  // Yaw 90 deg, tilted down 30 deg: forward = (0, cos 30, -sin 30).
  const View v({0, 0, 0}, deg2rad(90), deg2rad(30));
  const Pose T2 = v.T_world_camera();
  EXPECT_TRUE(T2.linear().col(2).isApprox(Eigen::Vector3d(0, std::cos(deg2rad(30)), -0.5), 1e-12));
  EXPECT_TRUE(v.forward().isApprox(T2.linear().col(2), 1e-12));
  EXPECT_NEAR(T2.linear().determinant(), 1.0, 1e-12);
  EXPECT_NEAR(wrapAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(-kPi / 2 - 2 * kPi), -kPi / 2, 1e-12);
}
