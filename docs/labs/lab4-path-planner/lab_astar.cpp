// Lab 4: a path planner. A* over a grid of the workspace, every edge checked with the mission's
// collision checker, then shortened where the UAV can fly straight. Read README.md first.
// Build, then grade: vantage lab check 4 --dir build
#include <chrono>
#include <cmath>
#include <limits>
#include <queue>
#include <vector>

#include "vantage/context.hpp"
#include "vantage/roles/collision_checker.hpp"
#include "vantage/roles/path_planner.hpp"

namespace vantage::path_planner {

class LabAStar : public PathPlanner {
 public:
  static void declareParameters(ParamBinder<LabAStar>& p) {
    p.add("grid_step_m", &LabAStar::step_, "edge of the search grid's cells").range(0.01, 1.0).withUnit("m");
    p.add("shortcut", &LabAStar::shortcut_, "drop waypoints the UAV can skip in a straight, free line");
  }
  void configure(const PlanningContext& ctx, const CollisionChecker& collision) override {
    ctx_ = &ctx;
    collision_ = &collision;
  }

  // Returns waypoints from (excluding) req.start to req.goal; the last one is req.goal itself.
  PlanResult plan(const PlanRequest& req) override {
    PlanResult r;
    // TODO(lab 4), step 1: a goal where the UAV cannot be (collision_->isFree) -> InvalidGoal.
    // TODO(lab 4), step 2: A* from the grid node nearest the start to the one nearest the goal
    //   (gridPoint / gridIndex below), 26 neighbours, each edge checked with isSegmentFree,
    //   cost = edge length, heuristic = straight-line distance to the goal node.
    //   No path -> Blocked.
    // TODO(lab 4), step 3: shortcuts: from each kept point, jump to the furthest later point
    //   it can reach in a free straight line.
    // Then fill r.waypoints (the goal last, with its yaw and tilt) and r.length_m (pathLength).
    (void)req;
    r.status = PlanStatus::Blocked;
    r.message = "lab 4: plan() is not written yet";
    return r;
  }

 private:
  // The search grid: nodes at workspace.min() + step * (i, j, k), i in [0, n[0]) etc.
  void gridSize(int n[3]) const {
    for (int a = 0; a < 3; ++a) n[a] = int(std::floor(ctx_->workspace().sizes()[a] / step_)) + 1;
  }
  Eigen::Vector3d gridPoint(int i, int j, int k) const {
    return ctx_->workspace().min() + step_ * Eigen::Vector3d(i, j, k);
  }
  std::size_t gridIndex(int i, int j, int k, const int n[3]) const { return (std::size_t(k) * n[1] + j) * n[0] + i; }

  const PlanningContext* ctx_ = nullptr;
  const CollisionChecker* collision_ = nullptr;
  double step_ = 0.1;
  bool shortcut_ = true;
};

}  // namespace vantage::path_planner

VANTAGE_EXPORT_PATH_PLANNER(lab_astar, vantage::path_planner::LabAStar,
                            "lab 4: A* over a grid of the workspace, then line-of-sight shortcuts")
