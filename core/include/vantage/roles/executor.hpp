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

/// Flies a planned path and captures clouds; knows only its estimated pose.
class Executor : public Plugin {
 public:
  ~Executor() override;
  /// The UAV's estimated view now (where it believes it is).
  virtual View currentView() const = 0;
  /// Flies through `waypoints` (the last one is the next best view), capturing help clouds at
  /// the intermediate ones and the main cloud at the last.
  virtual ExecutionResult execute(const std::vector<View>& waypoints, int iteration) = 0;
};

}  // namespace vantage
