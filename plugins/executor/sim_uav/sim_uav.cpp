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
  static void declareParameters(ParamBinder<SimUav>& p) {
    p.add("positioning", &SimUav::positioning_,
          "arrival error preset: gps (3 cm, 1 deg), mocap (1 mm, 0.1 deg), none, custom")
        .oneOf({"gps", "mocap", "none", "custom"});
    p.add("position_sigma_m", &SimUav::custom_position_sigma_m_,
          "per-axis standard deviation of the arrival position (custom)")
        .range(0, 10)
        .withUnit("m");
    p.add("yaw_sigma_deg", &SimUav::custom_yaw_sigma_deg_, "standard deviation of the arrival yaw (custom)")
        .range(0, 180)
        .withUnit("deg");
    p.add("depth_noise", &SimUav::depth_noise_, "axial depth noise sigma(z) = a + b (z - c)^2");
    p.add("noise_a_m", &SimUav::noise_a_m_, "depth noise a").range(0, 1).withUnit("m");
    p.add("noise_b_per_m", &SimUav::noise_b_per_m_, "depth noise b").range(0, 1).withUnit("1/m");
    p.add("noise_c_m", &SimUav::noise_c_m_, "depth noise c").range(0, 10).withUnit("m");
    p.add("help_clouds", &SimUav::help_, "capture a help cloud at every intermediate waypoint");
    p.add("pixel_step", &SimUav::pixel_step_, "capture every N-th pixel (1 = full 640 x 480)")
        .range(1, 64)
        .withUnit("px");
  }
  void configure(const PlanningContext& ctx, const sim::Scene* scene) override {
    if (!scene)
      throw PluginError(
          "sim_uav renders its captures from a simulated scene; this mission has none (scene.name: none)");
    ctx_ = &ctx;
    const PoseErrorModel m = positioningPreset(positioning_, custom_position_sigma_m_, custom_yaw_sigma_deg_);
    pos_sigma_ = m.position_sigma_m;
    yaw_sigma_ = m.yaw_sigma_rad;
    sim::DepthNoise noise;
    noise.enabled = depth_noise_;
    noise.a_m = noise_a_m_;
    noise.b_per_m = noise_b_per_m_;
    noise.c_m = noise_c_m_;
    camera_ = std::make_unique<sim::DepthCamera>(*scene, ctx.camera(), noise, pixel_step_, ctx.threads());
    rng_ = ctx.rng(*this);
    estimated_ = truth_ = ctx.uav().start;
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
      const double leg_s = std::max(dist / ctx_->uav().max_speed_mps, dyaw / ctx_->uav().max_yaw_rate_radps);
      res.flight_time_s += leg_s;
      clock_s_ += leg_s;
      View arrived = w;
      arrived.position_m += pos_sigma_ * drawVector(g, rng_);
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
      c.stamp_s = clock_s_;
      c.T_world_camera_estimated = estimated_.T_world_camera();
      c.points_camera = camera_->capture(truth_.T_world_camera(), rng_);
      res.captures.push_back(std::move(c));
      res.true_poses.push_back(truth_.T_world_camera());
    }
    return res;
  }

 private:
  const PlanningContext* ctx_ = nullptr;
  std::string positioning_ = "gps";
  double custom_position_sigma_m_ = 0.03, custom_yaw_sigma_deg_ = 1.0;
  bool depth_noise_ = true;
  double noise_a_m_ = 0.0012, noise_b_per_m_ = 0.0019, noise_c_m_ = 0.4;
  int pixel_step_ = 1;
  double clock_s_ = 0.0;  // mission flight clock: the stamps of the captures
  std::unique_ptr<sim::DepthCamera> camera_;
  double pos_sigma_ = 0.03, yaw_sigma_ = 0.0;
  bool help_ = true;
  std::mt19937_64 rng_;
  View estimated_, truth_;
};

}  // namespace vantage::executor

VANTAGE_EXPORT_EXECUTOR(sim_uav, vantage::executor::SimUav,
                        "simulated UAV with a ray-cast RGB-D camera and a GPS- or mocap-like positioning error")
