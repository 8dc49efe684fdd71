// OMPL's sampling-based planners in R^3 x yaw inside the workspace; state validity from the
// configured collision checker. The yaw of a waypoint turns the UAV on the way; the camera tilt
// stays that of the goal view. The state space is R^4 with the yaw scaled by `yaw_weight_m`
// (metres per radian): the informed samplers of BIT* and Informed RRT* support only real vector
// spaces, and the weight sets how much turning counts against flying in the path length.
#include <chrono>

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "vantage/context.hpp"
#include "vantage/errors.hpp"
#include "vantage/roles/collision_checker.hpp"
#include "vantage/roles/path_planner.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace vantage::path_planner {

namespace {
Eigen::Vector3d positionOf(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  return Eigen::Vector3d(v->values[0], v->values[1], v->values[2]);
}

// Motions are checked by the collision checker's own segment test (continuous or sampled as it
// is configured), so an OMPL path passes exactly the check the rest of Vantage applies.
class CheckerMotionValidator : public ob::MotionValidator {
 public:
  CheckerMotionValidator(const ob::SpaceInformationPtr& si, CollisionChecker& cc) : ob::MotionValidator(si), cc_(cc) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    if (!si_->isValid(b)) {
      ++invalid_;
      return false;
    }
    const bool ok = cc_.isSegmentFree(positionOf(a), positionOf(b));
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(a, b)) return true;
    // The last valid state: bisect along the segment.
    double lo = 0.0, hi = 1.0;
    ob::State* probe = si_->allocState();
    for (int i = 0; i < 12; ++i) {
      const double mid = 0.5 * (lo + hi);
      si_->getStateSpace()->interpolate(a, b, mid, probe);
      (si_->isValid(probe) && cc_.isSegmentFree(positionOf(a), positionOf(probe))) ? lo = mid : hi = mid;
    }
    if (last_valid.first) si_->getStateSpace()->interpolate(a, b, lo, last_valid.first);
    last_valid.second = lo;
    si_->freeState(probe);
    return false;
  }

 private:
  CollisionChecker& cc_;
};
}  // namespace

class Ompl : public PathPlanner {
 public:
  static ParamSchema declareParameters() {
    ParamSchema s;
    s.addString("planner", "rrt_connect", "OMPL planner")
        .oneOf({"rrt", "rrt_connect", "rrt_star", "prm_star", "bit_star", "informed_rrt_star"});
    s.addDouble("time_limit_s", 1.0, "planning time limit").range(1e-3, 600).withUnit("s");
    s.addBool("stop_at_first_solution", true, "stop when a path is found (reproducible); false: optimise until the limit");
    s.addDouble("range_m", 0.0, "extension step of the tree planners; 0 = OMPL's default").atLeast(0).withUnit("m");
    s.addDouble("check_resolution_m", 0.02, "OMPL's state sampling resolution along motions (the collision checker "
                                            "decides each motion)").range(1e-4, 10).withUnit("m");
    s.addBool("simplify", true, "shortcut and smooth the path (OMPL's PathSimplifier)");
    s.addDouble("yaw_weight_m", 0.1, "metres of path one radian of turning counts as").range(1e-4, 100).withUnit("m/rad");
    return s;
  }

  void configure(MissionContext& ctx, const ParamSet& p) override {
    if (!ctx.collision) throw PluginError("ompl needs a collision checker");
    if (ctx.workspace.isEmpty()) throw PluginError("ompl needs a workspace");
    ctx_ = &ctx;
    planner_ = p.getString("planner");
    time_ = p.getDouble("time_limit_s");
    first_ = p.getBool("stop_at_first_solution");
    range_ = p.getDouble("range_m");
    check_ = p.getDouble("check_resolution_m");
    simplify_ = p.getBool("simplify");
    yaw_w_ = p.getDouble("yaw_weight_m");
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    // OMPL seeds every planner from one process-wide generator that can be seeded only before its
    // first use: the first mission of a process is reproducible, later ones in it are not.
    static bool seeded = false;
    if (!seeded) {
      ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(ctx.seed ? ctx.seed : 1));
      seeded = true;
    }
  }

  PlanResult plan(const PlanRequest& req) override {
    const auto t0 = std::chrono::steady_clock::now();
    PlanResult r;
    CollisionChecker& cc = *ctx_->collision;
    if (!cc.isFree(req.goal.position_m)) {
      r.status = PlanResult::Status::InvalidGoal;
      r.message = "the goal view collides or lies outside the workspace";
      return r;
    }
    auto space = std::make_shared<ob::RealVectorStateSpace>(4);
    ob::RealVectorBounds bounds(4);
    for (int a = 0; a < 3; ++a) bounds.setLow(a, ctx_->workspace.min()[a]), bounds.setHigh(a, ctx_->workspace.max()[a]);
    bounds.setLow(3, -kPi * yaw_w_);
    bounds.setHigh(3, kPi * yaw_w_);
    space->setBounds(bounds);
    og::SimpleSetup ss(space);
    ss.setStateValidityChecker([&cc](const ob::State* s) {
      const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
      return cc.isFree(Eigen::Vector3d(v->values[0], v->values[1], v->values[2]));
    });
    ss.getSpaceInformation()->setStateValidityCheckingResolution(check_ / space->getMaximumExtent());
    ss.getSpaceInformation()->setMotionValidator(std::make_shared<CheckerMotionValidator>(ss.getSpaceInformation(), cc));
    const double w = yaw_w_;
    auto set = [w](ob::ScopedState<>& st, const View& v) {
      st[0] = v.position_m.x(), st[1] = v.position_m.y(), st[2] = v.position_m.z(), st[3] = wrapAngle(v.yaw_rad) * w;
    };
    ob::ScopedState<> start(space), goal(space);
    set(start, req.start);
    set(goal, req.goal);
    ss.setStartAndGoalStates(start, goal);
    const auto si = ss.getSpaceInformation();
    ob::PlannerPtr planner;
    if (planner_ == "rrt") planner = std::make_shared<og::RRT>(si);
    else if (planner_ == "rrt_connect") planner = std::make_shared<og::RRTConnect>(si);
    else if (planner_ == "rrt_star") planner = std::make_shared<og::RRTstar>(si);
    else if (planner_ == "prm_star") planner = std::make_shared<og::PRMstar>(si);
    else if (planner_ == "bit_star") planner = std::make_shared<og::BITstar>(si);
    else planner = std::make_shared<og::InformedRRTstar>(si);
    if (range_ > 0 && planner->params().hasParam("range")) planner->params().setParam("range", std::to_string(range_));
    ss.setPlanner(planner);
    ss.getProblemDefinition()->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
    ss.setup();
    ob::PlannerTerminationCondition ptc =
        first_ ? ob::plannerOrTerminationCondition(ob::timedPlannerTerminationCondition(time_),
                                                   ob::exactSolnPlannerTerminationCondition(ss.getProblemDefinition()))
               : ob::timedPlannerTerminationCondition(time_);
    ob::PlannerStatus status;
    try {
      status = ss.solve(ptc);
    } catch (const std::exception& e) {
      r.status = PlanResult::Status::Blocked;
      r.message = std::string("OMPL ") + planner_ + " failed: " + e.what();
      return r;
    }
    r.message = std::string("OMPL ") + planner_ + ": " + status.asString();
    if (status != ob::PlannerStatus::EXACT_SOLUTION) {
      r.status = status == ob::PlannerStatus::TIMEOUT || status == ob::PlannerStatus::APPROXIMATE_SOLUTION
                     ? PlanResult::Status::Timeout
                     : PlanResult::Status::Blocked;
      r.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return r;
    }
    if (simplify_) ss.simplifySolution();
    const og::PathGeometric& path = ss.getSolutionPath();
    for (std::size_t i = 1; i < path.getStateCount(); ++i) {
      const auto* v = path.getState(i)->as<ob::RealVectorStateSpace::StateType>();
      r.waypoints.emplace_back(Eigen::Vector3d(v->values[0], v->values[1], v->values[2]), v->values[3] / yaw_w_,
                               req.goal.tilt_rad);
    }
    if (r.waypoints.empty()) r.waypoints.push_back(req.goal);
    r.waypoints.back() = req.goal;  // exactly the view that was scored
    r.length_m = pathLength(req.start, r.waypoints);
    r.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }

 private:
  MissionContext* ctx_ = nullptr;
  std::string planner_ = "rrt_connect";
  double time_ = 1.0, range_ = 0.0, check_ = 0.02, yaw_w_ = 0.1;
  bool first_ = true, simplify_ = true;
};

}  // namespace vantage::path_planner

VANTAGE_EXPORT_PATH_PLANNER(ompl, vantage::path_planner::Ompl,
                            "OMPL RRT, RRTConnect, RRT*, PRM*, BIT*, Informed RRT* in R^3 x yaw")
