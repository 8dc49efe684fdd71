// Views spread evenly over a sphere (or the dome above a minimum elevation) around the target,
// each looking at its centre: the view-space of the NBV literature. Points follow the Fibonacci
// (golden-angle) spiral, which spaces them almost uniformly for any n.
#include <cmath>

#include "vantage/context.hpp"
#include "vantage/errors.hpp"
#include "vantage/roles/initializer.hpp"
#include "vantage/roles/look_at.hpp"

namespace vantage::initializer {

class ViewSphere : public Initializer {
 public:
  static void declareParameters(ParamBinder<ViewSphere>& p) {
    p.add("n", &ViewSphere::n_, "number of views").range(1, 100000);
    p.add("radius_m", &ViewSphere::r_, "distance from the target's centre").range(0.05, 100).withUnit("m");
    p.add("min_elevation_deg", &ViewSphere::min_elevation_deg_,
          "lowest elevation above the centre's horizontal plane (-90: full sphere)")
        .range(-90, 89)
        .withUnit("deg");
    p.add("max_elevation_deg", &ViewSphere::max_elevation_deg_, "highest elevation").range(-89, 90).withUnit("deg");
    p.require(
        "min_elevation_deg < max_elevation_deg",
        [](const ViewSphere& v) { return v.min_elevation_deg_ < v.max_elevation_deg_; },
        &ViewSphere::min_elevation_deg_, &ViewSphere::max_elevation_deg_);
  }
  void configure(const PlanningContext& ctx) override {
    centre_ = ctx.target().object().center_m;
    lo_ = std::sin(deg2rad(min_elevation_deg_));
    hi_ = std::sin(deg2rad(max_elevation_deg_));
  }
  std::vector<View> initialViews() override {
    // Uniform in z = sin(elevation) is uniform in area on the sphere (Archimedes).
    const double golden = kPi * (3.0 - std::sqrt(5.0));
    std::vector<View> views;
    for (int i = 0; i < n_; ++i) {
      const double z = hi_ - (hi_ - lo_) * (i + 0.5) / n_;
      const double ring = std::sqrt(1.0 - z * z), az = golden * i;
      const Eigen::Vector3d p = centre_ + r_ * Eigen::Vector3d(ring * std::cos(az), ring * std::sin(az), z);
      views.push_back(lookAt(p, centre_));
    }
    return views;
  }

 private:
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
  int n_ = 24;
  double r_ = 0.8, min_elevation_deg_ = 0.0, max_elevation_deg_ = 75.0, lo_ = 0.0, hi_ = 0.97;
};

}  // namespace vantage::initializer

VANTAGE_EXPORT_INITIALIZER(view_sphere, vantage::initializer::ViewSphere,
                           "views spread evenly on a sphere or dome around the target, looking at it")
