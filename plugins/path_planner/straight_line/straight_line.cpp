// The straight segment to the goal, checked with the collision checker.
#include <chrono>

#include "vantage/context.hpp"
#include "vantage/errors.hpp"
#include "vantage/roles/collision_checker.hpp"
#include "vantage/roles/path_planner.hpp"

namespace vantage::path_planner {

class StraightLine : public PathPlanner {
 public:
  static ParamSchema declareParameters() { return {}; }
  void configure(MissionContext& ctx, const ParamSet&) override {
    if (!ctx.collision) throw PluginError("straight_line needs a collision checker");
    ctx_ = &ctx;
  }
  PlanResult plan(const PlanRequest& req) override {
    const auto t0 = std::chrono::steady_clock::now();
    PlanResult r;
    if (!ctx_->collision->isFree(req.goal.position_m)) {
      r.status = PlanResult::Status::InvalidGoal;
      r.message = "the goal view collides or lies outside the workspace";
    } else if (!ctx_->collision->isSegmentFree(req.start.position_m, req.goal.position_m)) {
      r.status = PlanResult::Status::Blocked;
      r.message = "the straight segment to the goal collides";
    } else {
      r.waypoints = {req.goal};
      r.length_m = pathLength(req.start, r.waypoints);
    }
    r.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }

 private:
  MissionContext* ctx_ = nullptr;
};

}  // namespace vantage::path_planner

VANTAGE_EXPORT_PATH_PLANNER(straight_line, vantage::path_planner::StraightLine,
                            "the straight segment to the goal, or a blocked status")
