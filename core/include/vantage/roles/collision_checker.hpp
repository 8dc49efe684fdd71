#pragma once
#include <Eigen/Core>

#include "vantage/plugin.hpp"

namespace vantage {

/// Decides whether the UAV may be at a point, or fly a straight segment, on the current map.
class CollisionChecker : public Plugin {
 public:
  ~CollisionChecker() override;
  /// True when the UAV body centred at `p_world` is collision-free and inside the workspace.
  virtual bool isFree(const Eigen::Vector3d& p_world) = 0;
  /// True when every point of the segment a -> b is free.
  virtual bool isSegmentFree(const Eigen::Vector3d& a_world, const Eigen::Vector3d& b_world) = 0;
};

}  // namespace vantage
