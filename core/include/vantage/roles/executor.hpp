#pragma once
#include <string>
#include <vector>

#include "vantage/capture.hpp"
#include "vantage/geometry.hpp"
#include "vantage/plugin.hpp"

namespace vantage {

struct ExecutionResult {
  enum class Status { Success, Aborted };
  Status status = Status::Success;
  std::string message;
  std::vector<Capture> captures;  ///< help clouds at the waypoints, then the main cloud last
  double flight_time_s = 0.0;
  double path_length_m = 0.0;  ///< flown (true) path
};

/// How far the UAV's true pose may be from where it believes it is (Gaussian, per axis).
struct PoseErrorModel {
  double position_sigma_m = 0.0;
  double yaw_sigma_rad = 0.0;
};

/// Flies a planned path and captures clouds; knows only its estimated pose.
class Executor : public Plugin {
 public:
  ~Executor() override;
  /// The arrival error the UAV expects (robust scoring samples from it); zero when unknown.
  virtual PoseErrorModel poseErrorModel() const { return {}; }
  /// The UAV's estimated view now (where it believes it is).
  virtual View currentView() const = 0;
  /// Flies through `waypoints` (the last one is the next best view), capturing help clouds at
  /// the intermediate ones and the main cloud at the last.
  virtual ExecutionResult execute(const std::vector<View>& waypoints, int iteration) = 0;
};

}  // namespace vantage
