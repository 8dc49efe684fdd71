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
  static void declareParameters(ParamBinder<RandomShell>& p) {
    p.add("n", &RandomShell::n_, "number of views").range(1, 100000);
    p.add("min_radius_m", &RandomShell::r0_, "inner radius of the shell").range(0.05, 100).withUnit("m");
    p.add("max_radius_m", &RandomShell::r1_, "outer radius of the shell").range(0.05, 100).withUnit("m");
    p.add("min_elevation_deg", &RandomShell::min_elevation_deg_, "lowest elevation above the centre")
        .range(-90, 90)
        .withUnit("deg");
    p.add("max_elevation_deg", &RandomShell::max_elevation_deg_, "highest elevation").range(-90, 90).withUnit("deg");
    p.require(
        "min_radius_m <= max_radius_m", [](const RandomShell& s) { return s.r0_ <= s.r1_; }, &RandomShell::r0_,
        &RandomShell::r1_);
    p.require(
        "min_elevation_deg <= max_elevation_deg",
        [](const RandomShell& s) { return s.min_elevation_deg_ <= s.max_elevation_deg_; },
        &RandomShell::min_elevation_deg_, &RandomShell::max_elevation_deg_);
  }
  void configure(const PlanningContext& ctx) override {
    centre_ = ctx.target().object().center_m;
    e0_ = std::sin(deg2rad(min_elevation_deg_));
    e1_ = std::sin(deg2rad(max_elevation_deg_));
    seed_rng_ = ctx.rng(*this);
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
  double r0_ = 0.5, r1_ = 1.0, min_elevation_deg_ = 10.0, max_elevation_deg_ = 60.0, e0_ = 0.17, e1_ = 0.87;
  std::mt19937_64 seed_rng_;
};

}  // namespace vantage::initializer

VANTAGE_EXPORT_INITIALIZER(random_shell, vantage::initializer::RandomShell,
                           "random views between two radii around the target, reproducible from the seed")
