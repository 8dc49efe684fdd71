// The straight segment to the goal, checked with the collision checker.
#include <chrono>

#include "vantage/context.hpp"
#include "vantage/roles/collision_checker.hpp"
#include "vantage/roles/path_planner.hpp"

namespace vantage::path_planner {

class StraightLine : public PathPlanner {
 public:
  static void declareParameters(ParamBinder<StraightLine>&) {}
  void configure(const PlanningContext&, const CollisionChecker& collision) override { collision_ = &collision; }
  PlanResult plan(const PlanRequest& req) override {
    const auto t0 = std::chrono::steady_clock::now();
    PlanResult r;
    if (!collision_->isFree(req.goal.position_m)) {
      r.status = PlanStatus::InvalidGoal;
      r.message = "the goal view collides or lies outside the workspace";
    } else if (!collision_->isSegmentFree(req.start.position_m, req.goal.position_m)) {
      r.status = PlanStatus::Blocked;
      r.message = "the straight segment to the goal collides";
    } else {
      r.waypoints = {req.goal};
      r.length_m = pathLength(req.start, r.waypoints);
    }
    r.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }

 private:
  const CollisionChecker* collision_ = nullptr;
};

}  // namespace vantage::path_planner

VANTAGE_EXPORT_PATH_PLANNER(straight_line, vantage::path_planner::StraightLine,
                            "the straight segment to the goal, or a blocked status")
