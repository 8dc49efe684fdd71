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
CircleGeometry circleGeometry(double r_m, double h_m, double alpha_rad, double beta_rad, double tau_rad);

class Circular : public Initializer {
 public:
  static ParamSchema declareParameters();
  void configure(MissionContext& context, const ParamSet& params) override;
  std::vector<View> initialViews() override;

 private:
  TargetObject object_;
  double alpha_ = 0, beta_ = 0, tau_ = 0, phase_ = 0;
  int n_ = 24;
};

}  // namespace vantage::initializer
