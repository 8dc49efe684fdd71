#include "circular.hpp"

#include <cmath>

#include "vantage/context.hpp"
#include "vantage/errors.hpp"

namespace vantage::initializer {

bool circleExists(double alpha, double beta, double tau) {
  const double lower = tau + (alpha / 2 - beta);  // below the horizon: the lower frustum edge
  if (!(lower > 0 && lower < kPi / 2) || !(alpha / 2 > beta) || tau - (alpha / 2 - beta) <= -kPi / 2) return false;
  return std::tan(lower) > std::tan(tau - (alpha / 2 - beta));
}

CircleGeometry circleGeometry(double r, double h, double alpha, double beta, double tau) {
  const double t_minus = std::tan(tau - (alpha / 2 - beta));
  const double t_plus = std::tan(tau + (alpha / 2 - beta));
  if (!circleExists(alpha, beta, tau))
    throw ConfigError(
        "circular: no circle satisfies Eq. 4.1-4.2 for alpha/beta/tau (need tau + alpha/2 - beta in "
        "(0, 90) deg and alpha/2 > beta)");
  const double Z = t_plus * (2 * r * t_minus + h) / (t_plus - t_minus);  // Eq. 4.1
  const double R = Z / t_plus + r;                                       // Eq. 4.2
  return {R, Z};
}

void Circular::declareParameters(ParamBinder<Circular>& p) {
  p.add("n", &Circular::n_, "number of views, evenly spaced in azimuth").range(1, 3600);
  p.add("alpha_deg", &Circular::alpha_deg_, "vertical field of view used by Eq. 4.1-4.2 (thesis: 45)")
      .range(1, 179)
      .withUnit("deg");
  p.add("beta_deg", &Circular::beta_deg_, "margin absorbing positioning error (thesis: 10)")
      .range(0, 89)
      .withUnit("deg");
  p.add("tau_deg", &Circular::tau_deg_, "camera tilt below the horizon (thesis: 30.5)").range(-89, 89).withUnit("deg");
  p.add("phase_deg", &Circular::phase_deg_, "azimuth of the first view, from +x").range(-360, 360).withUnit("deg");
  p.require(
      "a circle satisfies Eq. 4.1-4.2: tau + alpha/2 - beta in (0, 90) deg and alpha/2 > beta",
      [](const Circular& c) { return circleExists(deg2rad(c.alpha_deg_), deg2rad(c.beta_deg_), deg2rad(c.tau_deg_)); },
      &Circular::alpha_deg_, &Circular::beta_deg_, &Circular::tau_deg_);
}

void Circular::configure(const PlanningContext& ctx) {
  object_ = ctx.target().object();
  alpha_ = deg2rad(alpha_deg_);
  beta_ = deg2rad(beta_deg_);
  tau_ = deg2rad(tau_deg_);
  phase_ = deg2rad(phase_deg_);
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
