// OMPL's sampling-based planners in R^3 x yaw inside the workspace; state validity from the
// configured collision checker. The yaw of a waypoint turns the UAV on the way; the camera tilt
// stays that of the goal view. The state space is R^4 with the yaw scaled by `yaw_weight_m`
// (metres per radian): the informed samplers of BIT* and Informed RRT* support only real vector
// spaces, and the weight sets how much turning counts against flying in the path length.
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

#include <chrono>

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
  CheckerMotionValidator(const ob::SpaceInformationPtr& si, const CollisionChecker& cc)
      : ob::MotionValidator(si), cc_(cc) {}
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
  const CollisionChecker& cc_;
};

// OMPL seeds every generator it creates from one process-wide seed generator. Re-seeding it
// before each plan makes every plan a function of the mission's seed, whatever ran before in the
// process (OMPL logs an error when re-seeded after first use; it is expected here, so muted).
void seedOmpl(std::uint64_t seed) {
  const ompl::msg::LogLevel level = ompl::msg::getLogLevel();
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed % 4294967291ULL) + 1);
  ompl::msg::setLogLevel(level);
}
}  // namespace

class Ompl : public PathPlanner {
 public:
  static void declareParameters(ParamBinder<Ompl>& p) {
    p.add("planner", &Ompl::planner_, "OMPL planner")
        .oneOf({"rrt", "rrt_connect", "rrt_star", "prm_star", "bit_star", "informed_rrt_star"});
    p.add("time_limit_s", &Ompl::time_, "planning time limit").range(1e-3, 600).withUnit("s");
    p.add("stop_at_first_solution", &Ompl::first_,
          "stop when a path is found (reproducible); false: optimise until the limit");
    p.add("range_m", &Ompl::range_, "extension step of the tree planners; 0 = OMPL's default").atLeast(0).withUnit("m");
    p.add("check_resolution_m", &Ompl::check_,
          "OMPL's state sampling resolution along motions (the collision checker decides each motion)")
        .range(1e-4, 10)
        .withUnit("m");
    p.add("simplify", &Ompl::simplify_, "shortcut and smooth the path (OMPL's PathSimplifier)");
    p.add("yaw_weight_m", &Ompl::yaw_w_, "metres of path one radian of turning counts as")
        .range(1e-4, 100)
        .withUnit("m/rad");
  }
  void configure(const PlanningContext& ctx, const CollisionChecker& collision) override {
    if (ctx.workspace().isEmpty()) throw PluginError("ompl needs a workspace");
    ctx_ = &ctx;
    collision_ = &collision;
    seed_ = ctx.seedFor(*this);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  }

  PlanResult plan(const PlanRequest& req) override {
    const auto t0 = std::chrono::steady_clock::now();
    PlanResult r;
    const CollisionChecker& cc = *collision_;
    seedOmpl(seed_ + plans_++);
    if (!cc.isFree(req.goal.position_m)) {
      r.status = PlanStatus::InvalidGoal;
      r.message = "the goal view collides or lies outside the workspace";
      return r;
    }
    auto space = std::make_shared<ob::RealVectorStateSpace>(4);
    ob::RealVectorBounds bounds(4);
    for (int a = 0; a < 3; ++a)
      bounds.setLow(a, ctx_->workspace().min()[a]), bounds.setHigh(a, ctx_->workspace().max()[a]);
    bounds.setLow(3, -kPi * yaw_w_);
    bounds.setHigh(3, kPi * yaw_w_);
    space->setBounds(bounds);
    og::SimpleSetup ss(space);
    ss.setStateValidityChecker([&cc](const ob::State* s) {
      const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
      return cc.isFree(Eigen::Vector3d(v->values[0], v->values[1], v->values[2]));
    });
    ss.getSpaceInformation()->setStateValidityCheckingResolution(check_ / space->getMaximumExtent());
    ss.getSpaceInformation()->setMotionValidator(
        std::make_shared<CheckerMotionValidator>(ss.getSpaceInformation(), cc));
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
    if (planner_ == "rrt")
      planner = std::make_shared<og::RRT>(si);
    else if (planner_ == "rrt_connect")
      planner = std::make_shared<og::RRTConnect>(si);
    else if (planner_ == "rrt_star")
      planner = std::make_shared<og::RRTstar>(si);
    else if (planner_ == "prm_star")
      planner = std::make_shared<og::PRMstar>(si);
    else if (planner_ == "bit_star")
      planner = std::make_shared<og::BITstar>(si);
    else
      planner = std::make_shared<og::InformedRRTstar>(si);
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
      r.status = PlanStatus::Blocked;
      r.message = std::string("OMPL ") + planner_ + " failed: " + e.what();
      return r;
    }
    r.message = std::string("OMPL ") + planner_ + ": " + status.asString();
    if (status != ob::PlannerStatus::EXACT_SOLUTION) {
      r.status = status == ob::PlannerStatus::TIMEOUT || status == ob::PlannerStatus::APPROXIMATE_SOLUTION
                     ? PlanStatus::Timeout
                     : PlanStatus::Blocked;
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
  const PlanningContext* ctx_ = nullptr;
  const CollisionChecker* collision_ = nullptr;
  std::uint64_t seed_ = 1, plans_ = 0;
  std::string planner_ = "rrt_connect";
  double time_ = 1.0, range_ = 0.0, check_ = 0.02, yaw_w_ = 0.1;
  bool first_ = true, simplify_ = true;
};

}  // namespace vantage::path_planner

VANTAGE_EXPORT_PATH_PLANNER(ompl, vantage::path_planner::Ompl,
                            "OMPL RRT, RRTConnect, RRT*, PRM*, BIT*, Informed RRT* in R^3 x yaw")
