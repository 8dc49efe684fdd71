#pragma once
#include "vantage/roles/initializer.hpp"
#include "vantage/target_volume.hpp"

namespace vantage::initializer {

/// Radius R (horizontal distance from the axis) and height Z (above the object's base) of the
/// circle of initial views, Eq. 4.1-4.2: the lower frustum edge (tau + alpha/2 - beta below the
/// horizon) touches the cylinder's near bottom edge, the upper edge (tau - alpha/2 + beta) its far
/// top edge.
struct CircleGeometry {
  double radius_m;
  double height_above_base_m;
};
/// Throws ConfigError when no circle satisfies the equations (see circleExists).
CircleGeometry circleGeometry(double r_m, double h_m, double alpha_rad, double beta_rad, double tau_rad);
/// Eq. 4.1-4.2 have a solution: the lower frustum edge points below the horizon (tau + alpha/2 -
/// beta in (0, 90) deg) and the margin leaves a field of view (alpha/2 > beta).
bool circleExists(double alpha_rad, double beta_rad, double tau_rad);

class Circular : public Initializer {
 public:
  static void declareParameters(ParamBinder<Circular>& p);
  void configure(const PlanningContext& context) override;
  std::vector<View> initialViews() override;

 private:
  TargetObject object_;
  int n_ = 24;
  double alpha_deg_ = 45.0, beta_deg_ = 10.0, tau_deg_ = 30.5, phase_deg_ = 0.0;
  double alpha_ = 0, beta_ = 0, tau_ = 0, phase_ = 0;
};

}  // namespace vantage::initializer
