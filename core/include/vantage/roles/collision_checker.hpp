#pragma once
#include <Eigen/Core>

#include "vantage/context.hpp"
#include "vantage/plugin.hpp"

namespace vantage {

/// Decides whether the UAV may be at a point, or fly a straight segment, on the current map.
///
/// Thread safety: the queries are const and may be called from several threads at once, as long
/// as the map does not change during the calls (the mission changes it only between stages).
/// A checker that caches data derived from the map rebuilds it under a lock when the map's
/// revision changes.
class CollisionChecker : public Plugin {
 public:
  ~CollisionChecker() override;
  virtual void configure(const PlanningContext& context) = 0;
  /// True when the UAV body centred at `p_world` is collision-free and inside the workspace.
  virtual bool isFree(const Eigen::Vector3d& p_world) const = 0;
  /// True when every point of the segment a -> b is free.
  virtual bool isSegmentFree(const Eigen::Vector3d& a_world, const Eigen::Vector3d& b_world) const = 0;
};
template <>
struct RoleOf<CollisionChecker> {
  static constexpr Role value = Role::CollisionChecker;
};

}  // namespace vantage
