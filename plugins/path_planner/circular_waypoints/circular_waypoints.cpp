// Thesis §4.5, Fig. 4.6: the circular views are safe waypoints that keep the object in view. The
// UAV travels along the circle, through the views between the one nearest to it and the one the
// next best view grew from, then to the next best view.
#include <chrono>
#include <cmath>

#include "vantage/context.hpp"
#include "vantage/roles/collision_checker.hpp"
#include "vantage/roles/path_planner.hpp"

namespace vantage::path_planner {

class CircularWaypoints : public PathPlanner {
 public:
  static void declareParameters(ParamBinder<CircularWaypoints>& p) {
    p.choice("on_collision", &CircularWaypoints::skip_, {{"skip", true}, {"fail", false}},
             "a circle waypoint that collides is skipped, or the plan fails");
    p.add("check_segments", &CircularWaypoints::check_segments_,
          "check every straight segment with the collision checker");
  }
  void configure(const PlanningContext& ctx, const CollisionChecker& collision) override {
    ctx_ = &ctx;
    collision_ = &collision;
  }

  PlanResult plan(const PlanRequest& req) override {
    const auto t0 = std::chrono::steady_clock::now();
    PlanResult res = planImpl(req);
    res.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
  }

 private:
  PlanResult planImpl(const PlanRequest& req) {
    PlanResult res;
    const auto& circle = ctx_->initialViews();
    const CollisionChecker& cc = *collision_;
    if (!cc.isFree(req.goal.position_m)) {
      res.status = PlanStatus::InvalidGoal;
      res.message = "the goal view collides or lies outside the workspace";
      return res;
    }
    const int n = int(circle.size());
    auto nearest = [&](const Eigen::Vector3d& p) {
      int best = 0;
      for (int i = 1; i < n; ++i)
        if ((circle[i].position_m - p).norm() < (circle[best].position_m - p).norm()) best = i;
      return best;
    };
    std::vector<View> wps;
    if (n > 0) {
      const int from = nearest(req.start.position_m);
      const int to =
          (req.goal_seed_index >= 0 && req.goal_seed_index < n) ? req.goal_seed_index : nearest(req.goal.position_m);
      const int fwd = ((to - from) % n + n) % n;  // steps counter-clockwise
      const int dir = fwd <= n - fwd ? 1 : -1;
      const int steps = dir > 0 ? fwd : n - fwd;
      for (int s = 0; s <= steps; ++s) {
        const View& w = circle[((from + dir * s) % n + n) % n];
        if ((w.position_m - req.start.position_m).norm() < 1e-3) continue;  // already there
        if ((w.position_m - req.goal.position_m).norm() < 1e-3) continue;   // the goal itself comes last
        // A waypoint is usable when it is free and reachable in a straight line from the last one.
        const bool ok = cc.isFree(w.position_m) &&
                        (!check_segments_ ||
                         cc.isSegmentFree(wps.empty() ? req.start.position_m : wps.back().position_m, w.position_m));
        if (!ok) {
          if (skip_) continue;
          res.status = PlanStatus::Blocked;
          res.message =
              "circle waypoint " + std::to_string(((from + dir * s) % n + n) % n) + " collides or is unreachable";
          return res;
        }
        wps.push_back(w);
      }
    }
    if (check_segments_ &&
        !cc.isSegmentFree(wps.empty() ? req.start.position_m : wps.back().position_m, req.goal.position_m)) {
      res.status = PlanStatus::Blocked;
      res.message = "the last leg to the goal collides";
      return res;
    }
    wps.push_back(req.goal);
    res.length_m = pathLength(req.start, wps);
    res.waypoints = std::move(wps);
    return res;
  }

  const PlanningContext* ctx_ = nullptr;
  const CollisionChecker* collision_ = nullptr;
  bool skip_ = true, check_segments_ = true;
};

}  // namespace vantage::path_planner

VANTAGE_EXPORT_PATH_PLANNER(circular_waypoints, vantage::path_planner::CircularWaypoints,
                            "thesis Fig. 4.6: along the circle of initial views, then to the next best view")
