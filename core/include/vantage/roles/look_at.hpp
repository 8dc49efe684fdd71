#pragma once
#include <cmath>

#include "vantage/geometry.hpp"

namespace vantage {

/// The view at `position` whose optical axis points at `target` (yaw and camera tilt).
inline View lookAt(const Eigen::Vector3d& position, const Eigen::Vector3d& target) {
  const Eigen::Vector3d d = target - position;
  return View(position, std::atan2(d.y(), d.x()), std::atan2(-d.z(), d.head<2>().norm()));
}

}  // namespace vantage
