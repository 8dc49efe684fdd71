#include "vantage/camera_model.hpp"

#include <cmath>
#include <sstream>

#include "vantage/geometry.hpp"

namespace vantage {

CameraModel CameraModel::fromFov(double hfov_deg, double vfov_deg, int width, int height, double near_m, double far_m) {
  CameraModel c;
  c.width = width;
  c.height = height;
  c.cx = width / 2.0;
  c.cy = height / 2.0;
  c.fx = c.cx / std::tan(deg2rad(hfov_deg) / 2.0);
  c.fy = c.cy / std::tan(deg2rad(vfov_deg) / 2.0);
  c.near_m = near_m;
  c.far_m = far_m;
  return c;
}

CameraModel CameraModel::primesense() { return fromFov(54.0, 45.0, 640, 480, 0.35, 3.0); }

double CameraModel::hfovRad() const { return std::atan(cx / fx) + std::atan((width - cx) / fx); }
double CameraModel::vfovRad() const { return std::atan(cy / fy) + std::atan((height - cy) / fy); }

FrustumBounds CameraModel::frustumAt(double d) const {
  return {-cx * d / fx, (width - cx) * d / fx, -cy * d / fy, (height - cy) * d / fy};
}

bool CameraModel::inFrustum(const Eigen::Vector3d& p) const {
  if (p.z() < near_m || p.z() > far_m) return false;
  const FrustumBounds b = frustumAt(p.z());
  return p.x() >= b.x_min && p.x() <= b.x_max && p.y() >= b.y_min && p.y() <= b.y_max;
}

std::vector<Eigen::Vector3d> CameraModel::subsampledRays() const {
  std::vector<Eigen::Vector3d> rays;
  const int cols = raysPerRow(), rows = raysPerColumn();
  rays.reserve(static_cast<std::size_t>(cols) * rows);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) rays.push_back(pixelRay((c + 0.5) * ray_step_px, (r + 0.5) * ray_step_px));
  return rays;
}

std::string CameraModel::validate() const {
  std::ostringstream os;
  auto need = [&](bool ok, const char* what, double v, const char* constraint) {
    if (!ok && os.tellp() == 0) os << what << " = " << v << ". Violated constraint: " << constraint;
  };
  need(fx > 0, "fx", fx, "fx > 0");
  need(fy > 0, "fy", fy, "fy > 0");
  need(width > 0, "width", width, "width > 0");
  need(height > 0, "height", height, "height > 0");
  need(near_m > 0, "near_m", near_m, "near_m > 0");
  need(far_m > near_m, "far_m", far_m, "far_m > near_m");
  need(ray_step_px >= 1 && ray_step_px <= std::min(width, height), "ray_step_px", ray_step_px,
       "1 <= ray_step_px <= min(width, height)");
  return os.str();
}

}  // namespace vantage
