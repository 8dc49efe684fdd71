// Re-flies a recorded run: each step returns the captures the recording made at that step (its
// clouds and estimated poses, and the true poses where the recording had them), whatever path
// the planner proposes. Useful for re-modelling a flight with another modeller, and as the
// executor of a mission without a simulated scene.
#include <spdlog/spdlog.h>

#include <cmath>

#include "vantage/capture_log.hpp"
#include "vantage/errors.hpp"
#include "vantage/roles/executor.hpp"

namespace vantage::executor {

class Replay : public Executor {
 public:
  static void declareParameters(ParamBinder<Replay>& p) {
    p.add("run", &Replay::run_,
          "the recorded run folder (holding clouds/poses.csv); relative to the working directory");
    p.add("position_sigma_m", &Replay::position_sigma_m_, "the recording's positioning error, for robust scoring")
        .range(0, 10)
        .withUnit("m");
    p.add("yaw_sigma_deg", &Replay::yaw_sigma_deg_, "the recording's yaw error").range(0, 180).withUnit("deg");
    p.require(
        "run is set", [](const Replay& r) { return !r.run_.empty(); }, &Replay::run_);
  }

  void configure(const PlanningContext& ctx, const sim::Scene*) override {
    log_ = readCaptureLog(run_);
    if (log_.empty()) throw IoError(run_ + "/clouds/poses.csv: the recording holds no capture");
    current_ = ctx.uav().start;
  }
  PoseErrorModel poseErrorModel() const override { return {position_sigma_m_, deg2rad(yaw_sigma_deg_)}; }
  View currentView() const override { return current_; }

  ExecutionResult execute(const std::vector<View>& waypoints, int iteration) override {
    ExecutionResult res;
    for (const auto& r : log_)
      if (r.capture.iteration == iteration) {
        res.captures.push_back(r.capture);
        if (r.T_world_camera_true) res.true_poses.push_back(*r.T_world_camera_true);
      }
    if (res.true_poses.size() != res.captures.size()) res.true_poses.clear();  // truth for all or none
    if (res.captures.empty() || res.captures.back().kind != CaptureKind::Main) {
      res.status = ExecutionStatus::Aborted;
      res.message = "the recording in '" + run_ + "' has no main cloud at step " + std::to_string(iteration);
      res.captures.clear();
      res.true_poses.clear();
      return res;
    }
    const View recorded = res.captures.back().view_commanded;
    if (!waypoints.empty() && (waypoints.back().position_m - recorded.position_m).norm() > 1e-3)
      spdlog::warn(
          "replay: step {}: the planner chose ({:.3f}, {:.3f}, {:.3f}), the recording flew to ({:.3f}, {:.3f}, "
          "{:.3f}); replaying the recording",
          iteration, waypoints.back().position_m.x(), waypoints.back().position_m.y(), waypoints.back().position_m.z(),
          recorded.position_m.x(), recorded.position_m.y(), recorded.position_m.z());
    Eigen::Vector3d prev = current_.position_m;
    for (const auto& c : res.captures) {
      const Eigen::Vector3d p = c.T_world_camera_estimated.translation();
      res.path_length_m += (p - prev).norm();
      prev = p;
    }
    res.flight_time_s = std::max(0.0, res.captures.back().stamp_s - last_stamp_s_);
    last_stamp_s_ = res.captures.back().stamp_s;
    current_ = viewOf(res.captures.back().T_world_camera_estimated);
    return res;
  }

 private:
  // The view (position, yaw, tilt) whose camera pose is T (the UAV cannot roll).
  static View viewOf(const Pose& T) {
    const Eigen::Vector3d f = T.linear().col(2);  // optical axis in the world
    return View(T.translation(), std::atan2(f.y(), f.x()), std::atan2(-f.z(), f.head<2>().norm()));
  }

  std::string run_;
  double position_sigma_m_ = 0.0, yaw_sigma_deg_ = 0.0;
  std::vector<RecordedCapture> log_;
  View current_;
  double last_stamp_s_ = 0.0;
};

}  // namespace vantage::executor

VANTAGE_EXPORT_EXECUTOR(replay, vantage::executor::Replay,
                        "re-flies a recorded run's captures (clouds and estimated poses) from its run folder")
