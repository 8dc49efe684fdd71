// Lab 4, the instructors' solution: A* over a grid of the workspace, then shortcuts.
// (The students' starter is docs/labs/lab4-path-planner/lab_astar.cpp; the test labs.Lab4 builds
// both out of tree and checks that this one passes `vantage lab check 4` and the starter fails.)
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

  PlanResult plan(const PlanRequest& req) override {
    const auto t0 = std::chrono::steady_clock::now();
    PlanResult r;
    const Eigen::Vector3d start = req.start.position_m, goal = req.goal.position_m;
    if (!collision_->isFree(goal)) {
      r.status = PlanStatus::InvalidGoal;
      r.message = "the goal collides or lies outside the workspace";
      return r;
    }
    std::vector<Eigen::Vector3d> points;
    if (collision_->isSegmentFree(start, goal)) {
      points = {goal};
    } else {
      points = search(start, goal);
      if (points.empty()) {
        r.status = PlanStatus::Blocked;
        r.message = "no free path on the search grid";
        return r;
      }
    }
    if (shortcut_) points = shortcuts(start, points);
    for (std::size_t i = 0; i + 1 < points.size(); ++i) r.waypoints.emplace_back(points[i], req.goal.yaw_rad, 0.0);
    r.waypoints.push_back(req.goal);
    r.length_m = pathLength(req.start, r.waypoints);
    r.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }

 private:
  // Grid nodes at origin + step * (i, j, k) over the workspace; the start and the goal join the
  // grid at the free nodes they see nearest.
  std::vector<Eigen::Vector3d> search(const Eigen::Vector3d& start, const Eigen::Vector3d& goal) const {
    const Box3d& ws = ctx_->workspace();
    const Eigen::Vector3d origin = ws.min();
    int n[3];
    for (int a = 0; a < 3; ++a) n[a] = int(std::floor(ws.sizes()[a] / step_)) + 1;
    const std::size_t cells = std::size_t(n[0]) * n[1] * n[2];
    auto point = [&](std::size_t id) {
      const int i = int(id % n[0]), j = int(id / n[0] % n[1]), k = int(id / (std::size_t(n[0]) * n[1]));
      return Eigen::Vector3d(origin + step_ * Eigen::Vector3d(i, j, k));
    };
    auto nearest = [&](const Eigen::Vector3d& p) {
      std::size_t best = cells;
      double best_d = std::numeric_limits<double>::infinity();
      int c[3];
      for (int a = 0; a < 3; ++a) c[a] = int(std::lround((p[a] - origin[a]) / step_));
      for (int dk = -1; dk <= 1; ++dk)
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int i = c[0] + di, j = c[1] + dj, k = c[2] + dk;
            if (i < 0 || j < 0 || k < 0 || i >= n[0] || j >= n[1] || k >= n[2]) continue;
            const std::size_t id = (std::size_t(k) * n[1] + j) * n[0] + i;
            const Eigen::Vector3d q = point(id);
            const double d = (q - p).norm();
            if (d < best_d && collision_->isSegmentFree(p, q)) best = id, best_d = d;
          }
      return best;
    };
    const std::size_t s = nearest(start), g = nearest(goal);
    if (s == cells || g == cells) return {};

    std::vector<double> cost(cells, std::numeric_limits<double>::infinity());
    std::vector<std::size_t> parent(cells, cells);
    std::vector<char> closed(cells, 0);
    using Entry = std::pair<double, std::size_t>;  // f = g + h, node
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    const Eigen::Vector3d goal_point = point(g);
    cost[s] = 0;
    open.push({(point(s) - goal_point).norm(), s});
    while (!open.empty()) {
      const std::size_t u = open.top().second;
      open.pop();
      if (closed[u]) continue;
      closed[u] = 1;
      if (u == g) break;
      const Eigen::Vector3d pu = point(u);
      const int i = int(u % n[0]), j = int(u / n[0] % n[1]), k = int(u / (std::size_t(n[0]) * n[1]));
      for (int dk = -1; dk <= 1; ++dk)
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            if (!di && !dj && !dk) continue;
            const int a = i + di, b = j + dj, c = k + dk;
            if (a < 0 || b < 0 || c < 0 || a >= n[0] || b >= n[1] || c >= n[2]) continue;
            const std::size_t v = (std::size_t(c) * n[1] + b) * n[0] + a;
            if (closed[v]) continue;
            const Eigen::Vector3d pv = point(v);
            const double w = cost[u] + (pv - pu).norm();
            if (w >= cost[v] || !collision_->isSegmentFree(pu, pv)) continue;
            cost[v] = w;
            parent[v] = u;
            open.push({w + (pv - goal_point).norm(), v});
          }
    }
    if (!closed[g]) return {};
    std::vector<Eigen::Vector3d> path{goal};
    for (std::size_t v = g; v != cells; v = parent[v]) path.push_back(point(v));
    return {path.rbegin(), path.rend()};
  }

  // Greedy line of sight: from each kept point, jump to the furthest later point it sees.
  std::vector<Eigen::Vector3d> shortcuts(const Eigen::Vector3d& start, const std::vector<Eigen::Vector3d>& pts) const {
    std::vector<Eigen::Vector3d> out;
    Eigen::Vector3d from = start;
    std::size_t i = 0;
    while (i < pts.size()) {
      std::size_t j = pts.size() - 1;
      while (j > i && !collision_->isSegmentFree(from, pts[j])) --j;
      out.push_back(pts[j]);
      from = pts[j];
      i = j + 1;
    }
    return out;
  }

  const PlanningContext* ctx_ = nullptr;
  const CollisionChecker* collision_ = nullptr;
  double step_ = 0.1;
  bool shortcut_ = true;
};

}  // namespace vantage::path_planner

VANTAGE_EXPORT_PATH_PLANNER(lab_astar, vantage::path_planner::LabAStar,
                            "lab 4: A* over a grid of the workspace, then line-of-sight shortcuts")
