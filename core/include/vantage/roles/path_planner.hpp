#pragma once
#include <string>
#include <vector>

#include "vantage/geometry.hpp"
#include "vantage/plugin.hpp"

namespace vantage {

struct PlanRequest {
  View start;           ///< the UAV's current (estimated) view
  View goal;            ///< the next best view
  int goal_seed_index;  ///< index into MissionContext::initial_views the goal grew from, or -1
};

struct PlanResult {
  enum class Status { Success, Blocked, Timeout, InvalidGoal };
  Status status = Status::Success;
  std::string message;
  std::vector<View> waypoints;  ///< excluding start, ending with the goal
  double length_m = 0.0;
  double planning_time_s = 0.0;
};
const char* toString(PlanResult::Status status);

/// Plans a collision-free path to the next view (thesis §4.5).
class PathPlanner : public Plugin {
 public:
  ~PathPlanner() override;
  virtual PlanResult plan(const PlanRequest& request) = 0;
};

double pathLength(const View& start, const std::vector<View>& waypoints);

}  // namespace vantage
