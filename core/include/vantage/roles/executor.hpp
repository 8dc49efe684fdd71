#pragma once
#include <string>
#include <vector>

#include "vantage/capture.hpp"
#include "vantage/context.hpp"
#include "vantage/geometry.hpp"
#include "vantage/plugin.hpp"
#include "vantage/status.hpp"

namespace vantage {

namespace sim {
class Scene;
}

struct ExecutionResult {
  ExecutionStatus status = ExecutionStatus::Success;
  std::string message;
  std::vector<Capture> captures;  ///< help clouds on the way, then the main cloud last
  /// Ground truth of each capture's camera pose (simulators only; empty otherwise, else one
  /// per capture). Only the evaluation reads it.
  std::vector<Pose> true_poses;
  double flight_time_s = 0.0;
  double path_length_m = 0.0;  ///< flown path (the true one where known)
};

/// Flies a planned path and captures clouds; reports only the UAV's estimated pose.
class Executor : public Plugin {
 public:
  ~Executor() override;
  /// `ground_truth`: the simulated world, for executors that render captures from it; nullptr
  /// when the mission has no scene (a real UAV, a replay).
  virtual void configure(const PlanningContext& context, const sim::Scene* ground_truth) = 0;
  /// The arrival error the UAV expects (robust scoring samples from it); zero when unknown.
  virtual PoseErrorModel poseErrorModel() const { return {}; }
  /// The UAV's estimated view now (where it believes it is).
  virtual View currentView() const = 0;
  /// Flies through `waypoints` (the last one is the next best view), capturing help clouds on
  /// the way and the main cloud at the last.
  virtual ExecutionResult execute(const std::vector<View>& waypoints, int iteration) = 0;
};
template <>
struct RoleOf<Executor> {
  static constexpr Role value = Role::Executor;
};

}  // namespace vantage
