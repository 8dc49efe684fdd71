// A collision checker whose points are all free and whose segments throw: the mission checks
// points itself, the path planner checks segments, and the failure must be named as the
// checker's, not the planner's.
#include <stdexcept>

#include "vantage/roles/collision_checker.hpp"

namespace {
class CollisionThrows : public vantage::CollisionChecker {
 public:
  static void declareParameters(vantage::ParamBinder<CollisionThrows>&) {}
  void configure(const vantage::PlanningContext&) override {}
  bool isFree(const Eigen::Vector3d&) const override { return true; }
  bool isSegmentFree(const Eigen::Vector3d&, const Eigen::Vector3d&) const override {
    throw std::runtime_error("the map server is down");
  }
};
}  // namespace

VANTAGE_EXPORT_COLLISION_CHECKER(test_collision_throws, CollisionThrows, "test: every segment throws")
