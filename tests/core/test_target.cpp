#include <gtest/gtest.h>

#include "vantage/target_volume.hpp"

using namespace vantage;

TEST(TargetVolume, ThesisCube) {
  // Thesis §5.2.1: r = 0.1, h = 0.2, 1.5x -> a 0.3 m cube centred on the object.
  const TargetVolume t({{0, 0, 1.0}, 0.1, 0.2}, 1.5, TargetVolume::Shape::Cube);
  EXPECT_TRUE(t.box().min().isApprox(Eigen::Vector3d(-0.15, -0.15, 0.85)));
  EXPECT_TRUE(t.box().max().isApprox(Eigen::Vector3d(0.15, 0.15, 1.15)));
  EXPECT_TRUE(t.contains({0.14, -0.14, 1.14}));
  EXPECT_FALSE(t.contains({0.16, 0, 1.0}));
}

TEST(TargetVolume, CubeVersusPerAxis) {
  const TargetObject tall{{1, 2, 0.5}, 0.1, 0.4};
  const TargetVolume cube(tall, 1.5, TargetVolume::Shape::Cube);  // edge 1.5 * max(0.2, 0.4) = 0.6
  EXPECT_TRUE(cube.box().sizes().isApprox(Eigen::Vector3d(0.6, 0.6, 0.6)));
  const TargetVolume axis(tall, 1.5, TargetVolume::Shape::PerAxis);  // 1.5 * (0.2, 0.2, 0.4)
  EXPECT_TRUE(axis.box().sizes().isApprox(Eigen::Vector3d(0.3, 0.3, 0.6)));
  EXPECT_TRUE(axis.box().center().isApprox(Eigen::Vector3d(1, 2, 0.5)));
  EXPECT_EQ(TargetVolume::parseShape("per_axis"), TargetVolume::Shape::PerAxis);
}
