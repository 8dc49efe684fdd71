#include "circular.hpp"

#include <cmath>

#include "vantage/context.hpp"
#include "vantage/errors.hpp"

namespace vantage::initializer {

CircleGeometry circleGeometry(double r, double h, double alpha, double beta, double tau) {
  const double t_minus = std::tan(tau - (alpha / 2 - beta));
  const double t_plus = std::tan(tau + (alpha / 2 - beta));
  if (!(t_plus > t_minus) || t_plus <= 0)
    throw ConfigError("circular: no circle satisfies Eq. 4.1-4.2 for alpha/beta/tau (need tau + alpha/2 - beta in "
                      "(0, 90) deg and alpha/2 > beta)");
  const double Z = t_plus * (2 * r * t_minus + h) / (t_plus - t_minus);  // Eq. 4.1
  const double R = Z / t_plus + r;                                      // Eq. 4.2
  return {R, Z};
}

ParamSchema Circular::declareParameters() {
  ParamSchema s;
  s.addInt("n", 24, "number of views, evenly spaced in azimuth").range(1, 3600);
  s.addDouble("alpha_deg", 45.0, "vertical field of view used by Eq. 4.1-4.2 (thesis: 45)").range(1, 179).withUnit("deg");
  s.addDouble("beta_deg", 10.0, "margin absorbing positioning error (thesis: 10)").range(0, 89).withUnit("deg");
  s.addDouble("tau_deg", 30.5, "camera tilt below the horizon (thesis: 30.5)").range(-89, 89).withUnit("deg");
  s.addDouble("phase_deg", 0.0, "azimuth of the first view, from +x").range(-360, 360).withUnit("deg");
  return s;
}

void Circular::configure(MissionContext& ctx, const ParamSet& p) {
  object_ = ctx.target.object();
  n_ = static_cast<int>(p.getInt("n"));
  alpha_ = deg2rad(p.getDouble("alpha_deg"));
  beta_ = deg2rad(p.getDouble("beta_deg"));
  tau_ = deg2rad(p.getDouble("tau_deg"));
  phase_ = deg2rad(p.getDouble("phase_deg"));
  circleGeometry(object_.radius_m, object_.height_m, alpha_, beta_, tau_);  // fail early on bad angles
}

std::vector<View> Circular::initialViews() {
  const CircleGeometry g = circleGeometry(object_.radius_m, object_.height_m, alpha_, beta_, tau_);
  const Eigen::Vector3d& c = object_.center_m;
  const double z = c.z() - object_.height_m / 2 + g.height_above_base_m;
  std::vector<View> views;
  for (int i = 0; i < n_; ++i) {
    const double az = phase_ + 2.0 * kPi * i / n_;
    const Eigen::Vector3d p(c.x() + g.radius_m * std::cos(az), c.y() + g.radius_m * std::sin(az), z);
    views.emplace_back(p, wrapAngle(az + kPi), tau_);  // facing the axis
  }
  return views;
}

}  // namespace vantage::initializer

VANTAGE_EXPORT_INITIALIZER(circular, vantage::initializer::Circular,
                           "thesis Eq. 4.1-4.2: n views on a circle that frames the object")
