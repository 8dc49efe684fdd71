#pragma once
#include <string>
#include <vector>

#include "vantage/context.hpp"
#include "vantage/geometry.hpp"
#include "vantage/plugin.hpp"
#include "vantage/roles/collision_checker.hpp"
#include "vantage/status.hpp"

namespace vantage {

struct PlanRequest {
  View start;                ///< the UAV's current (estimated) view
  View goal;                 ///< the next best view
  int goal_seed_index = -1;  ///< index into PlanningContext::initialViews() the goal grew from, or -1
};

struct PlanResult {
  PlanStatus status = PlanStatus::Success;
  std::string message;
  std::vector<View> waypoints;  ///< excluding start, ending with the goal
  double length_m = 0.0;
  double planning_time_s = 0.0;
};

/// Plans a collision-free path to the next view (thesis §4.5).
class PathPlanner : public Plugin {
 public:
  ~PathPlanner() override;
  /// `collision` is the mission's checker (it outlives the plugin).
  virtual void configure(const PlanningContext& context, const CollisionChecker& collision) = 0;
  virtual PlanResult plan(const PlanRequest& request) = 0;
};
template <>
struct RoleOf<PathPlanner> {
  static constexpr Role value = Role::PathPlanner;
};

double pathLength(const View& start, const std::vector<View>& waypoints);

}  // namespace vantage
