// A simulated UAV: flies waypoints at a maximum speed and yaw rate, arrives with a position and
// yaw error drawn from its positioning model, believes it is where it was sent, and captures
// depth clouds from where it really is.
#include <cmath>

#include "vantage/context.hpp"
#include "vantage/errors.hpp"
#include "vantage/roles/executor.hpp"
#include "vantage/sim/depth_camera.hpp"
#include "vantage/sim/scene.hpp"

namespace vantage::executor {

class SimUav : public Executor {
 public:
  static ParamSchema declareParameters() {
    ParamSchema s;
    s.addString("positioning", "gps", "arrival error preset: gps (3 cm, 1 deg), mocap (1 mm, 0.1 deg), none, custom")
        .oneOf({"gps", "mocap", "none", "custom"});
    s.addDouble("position_sigma_m", 0.03, "per-axis standard deviation of the arrival position (custom)")
        .range(0, 10).withUnit("m");
    s.addDouble("yaw_sigma_deg", 1.0, "standard deviation of the arrival yaw (custom)").range(0, 180).withUnit("deg");
    s.addBool("depth_noise", true, "axial depth noise sigma(z) = a + b (z - c)^2");
    s.addDouble("noise_a_m", 0.0012, "depth noise a").range(0, 1).withUnit("m");
    s.addDouble("noise_b_per_m", 0.0019, "depth noise b").range(0, 1).withUnit("1/m");
    s.addDouble("noise_c_m", 0.4, "depth noise c").range(0, 10).withUnit("m");
    s.addBool("help_clouds", true, "capture a help cloud at every intermediate waypoint");
    s.addInt("pixel_step", 1, "capture every N-th pixel (1 = full 640 x 480)").range(1, 64).withUnit("px");
    return s;
  }

  void configure(MissionContext& ctx, const ParamSet& p) override {
    if (!ctx.scene) throw PluginError("sim_uav needs a simulated scene");
    ctx_ = &ctx;
    const std::string preset = p.getString("positioning");
    if (preset == "gps") pos_sigma_ = 0.03, yaw_sigma_ = deg2rad(1.0);
    else if (preset == "mocap") pos_sigma_ = 0.001, yaw_sigma_ = deg2rad(0.1);
    else if (preset == "none") pos_sigma_ = 0.0, yaw_sigma_ = 0.0;
    else pos_sigma_ = p.getDouble("position_sigma_m"), yaw_sigma_ = deg2rad(p.getDouble("yaw_sigma_deg"));
    sim::DepthNoise noise;
    noise.enabled = p.getBool("depth_noise");
    noise.a_m = p.getDouble("noise_a_m");
    noise.b_per_m = p.getDouble("noise_b_per_m");
    noise.c_m = p.getDouble("noise_c_m");
    camera_ = std::make_unique<sim::DepthCamera>(*ctx.scene, ctx.camera, noise, int(p.getInt("pixel_step")));
    help_ = p.getBool("help_clouds");
    rng_ = ctx.rng("executor");
    estimated_ = truth_ = ctx.uav.start;
  }

  View currentView() const override { return estimated_; }
  PoseErrorModel poseErrorModel() const override { return {pos_sigma_, yaw_sigma_}; }

  ExecutionResult execute(const std::vector<View>& waypoints, int iteration) override {
    ExecutionResult res;
    std::normal_distribution<double> g(0.0, 1.0);
    for (std::size_t i = 0; i < waypoints.size(); ++i) {
      const View& w = waypoints[i];
      const double dist = (w.position_m - estimated_.position_m).norm();
      const double dyaw = std::abs(wrapAngle(w.yaw_rad - estimated_.yaw_rad));
      res.flight_time_s += std::max(dist / ctx_->uav.max_speed_mps, dyaw / ctx_->uav.max_yaw_rate_radps);
      View arrived = w;
      arrived.position_m += pos_sigma_ * Eigen::Vector3d(g(rng_), g(rng_), g(rng_));
      arrived.yaw_rad = wrapAngle(w.yaw_rad + yaw_sigma_ * g(rng_));
      res.path_length_m += (arrived.position_m - truth_.position_m).norm();
      truth_ = arrived;
      estimated_ = w;  // the controller converged on its estimate
      const bool last = i + 1 == waypoints.size();
      if (!last && !help_) continue;
      Capture c;
      c.kind = last ? CaptureKind::Main : CaptureKind::Help;
      c.iteration = iteration;
      c.view_commanded = w;
      c.T_world_camera_estimated = estimated_.T_world_camera();
      c.T_world_camera_true = truth_.T_world_camera();
      c.points_camera = camera_->capture(c.T_world_camera_true, rng_);
      res.captures.push_back(std::move(c));
    }
    return res;
  }

  void reset() override { estimated_ = truth_ = ctx_->uav.start; }

 private:
  MissionContext* ctx_ = nullptr;
  std::unique_ptr<sim::DepthCamera> camera_;
  double pos_sigma_ = 0.03, yaw_sigma_ = 0.0;
  bool help_ = true;
  std::mt19937_64 rng_;
  View estimated_, truth_;
};

}  // namespace vantage::executor

VANTAGE_EXPORT_EXECUTOR(sim_uav, vantage::executor::SimUav,
                        "simulated UAV with a ray-cast RGB-D camera and a GPS- or mocap-like positioning error")
