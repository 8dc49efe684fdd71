#pragma once
// The target volume: an axis-aligned box around the object's rough pose and size (thesis §5.2.1).
#include <string>

#include "vantage/geometry.hpp"

namespace vantage {

struct TargetObject {
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();  ///< centre of the bounding cylinder, world
  double radius_m = 0.1;
  double height_m = 0.2;
};

class TargetVolume {
 public:
  enum class Shape { Cube, PerAxis };

  TargetVolume() = default;
  /// Cube: edge = scale * max(2r, h) (reproduces the thesis' 0.3 m cube for r = 0.1, h = 0.2);
  /// PerAxis: scale * (2r, 2r, h). Both centred on the object.
  TargetVolume(const TargetObject& object, double scale, Shape shape);

  const TargetObject& object() const { return object_; }
  const Box3d& box() const { return box_; }
  bool contains(const Eigen::Vector3d& p) const { return box_.contains(p); }

  static Shape parseShape(const std::string& s);  ///< "cube" | "per_axis"

 private:
  TargetObject object_;
  Box3d box_;
};

}  // namespace vantage
