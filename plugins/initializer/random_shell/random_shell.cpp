// Random views between two radii around the target, uniform in volume over the shell (and in an
// elevation band), each looking at the target's centre; reproducible from the run's seed.
#include <cmath>
#include <random>

#include "vantage/context.hpp"
#include "vantage/errors.hpp"
#include "vantage/roles/initializer.hpp"
#include "vantage/roles/look_at.hpp"

namespace vantage::initializer {

class RandomShell : public Initializer {
 public:
  static ParamSchema declareParameters() {
    ParamSchema s;
    s.addInt("n", 24, "number of views").range(1, 100000);
    s.addDouble("min_radius_m", 0.5, "inner radius of the shell").range(0.05, 100).withUnit("m");
    s.addDouble("max_radius_m", 1.0, "outer radius of the shell").range(0.05, 100).withUnit("m");
    s.addDouble("min_elevation_deg", 10.0, "lowest elevation above the centre").range(-90, 90).withUnit("deg");
    s.addDouble("max_elevation_deg", 60.0, "highest elevation").range(-90, 90).withUnit("deg");
    return s;
  }
  void configure(MissionContext& ctx, const ParamSet& p) override {
    centre_ = ctx.target.object().center_m;
    n_ = int(p.getInt("n"));
    r0_ = p.getDouble("min_radius_m");
    r1_ = p.getDouble("max_radius_m");
    e0_ = std::sin(deg2rad(p.getDouble("min_elevation_deg")));
    e1_ = std::sin(deg2rad(p.getDouble("max_elevation_deg")));
    if (r1_ < r0_) throw ConfigError("random_shell: max_radius_m must be at least min_radius_m");
    if (e1_ < e0_) throw ConfigError("random_shell: max_elevation_deg must be at least min_elevation_deg");
    seed_rng_ = ctx.rng("initializer.random_shell");
  }
  std::vector<View> initialViews() override {
    std::mt19937_64 rng = seed_rng_;  // the same views on every call
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<View> views;
    for (int i = 0; i < n_; ++i) {
      // Uniform in volume: r^3 uniform between the radii; z = sin(elevation) uniform in the band.
      const double r = std::cbrt(r0_ * r0_ * r0_ + u(rng) * (r1_ * r1_ * r1_ - r0_ * r0_ * r0_));
      const double z = e0_ + u(rng) * (e1_ - e0_), az = 2.0 * kPi * u(rng), ring = std::sqrt(1.0 - z * z);
      views.push_back(lookAt(centre_ + r * Eigen::Vector3d(ring * std::cos(az), ring * std::sin(az), z), centre_));
    }
    return views;
  }

 private:
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
  int n_ = 24;
  double r0_ = 0.5, r1_ = 1.0, e0_ = 0.17, e1_ = 0.87;
  std::mt19937_64 seed_rng_;
};

}  // namespace vantage::initializer

VANTAGE_EXPORT_INITIALIZER(random_shell, vantage::initializer::RandomShell,
                           "random views between two radii around the target, reproducible from the seed")
