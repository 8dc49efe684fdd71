// NLopt's derivative-free local and global algorithms over the view position (and optionally its
// yaw) inside a box around the best initial view. Collisions are a penalty: a colliding view
// evaluates to -1, below every feasible score, so every algorithm (also those without constraint
// support) avoids it; the best feasible view seen is returned.
#include <cmath>
#include <exception>
#include <map>
#include <nlopt.hpp>
#include <utility>

#include "vantage/context.hpp"
#include "vantage/errors.hpp"
#include "vantage/roles/optimizer.hpp"

namespace vantage::optimizer {

namespace {
// In the order the docs list them.
const std::vector<std::pair<std::string, nlopt::algorithm>> kAlgorithms = {
    {"cobyla", nlopt::LN_COBYLA}, {"bobyqa", nlopt::LN_BOBYQA},     {"neldermead", nlopt::LN_NELDERMEAD},
    {"sbplx", nlopt::LN_SBPLX},   {"direct_l", nlopt::GN_DIRECT_L}, {"crs2", nlopt::GN_CRS2_LM}};

const char* statusName(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "NLOPT_SUCCESS";
    case nlopt::STOPVAL_REACHED:
      return "NLOPT_STOPVAL_REACHED";
    case nlopt::FTOL_REACHED:
      return "NLOPT_FTOL_REACHED";
    case nlopt::XTOL_REACHED:
      return "NLOPT_XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED:
      return "NLOPT_MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED:
      return "NLOPT_MAXTIME_REACHED";
    case nlopt::ROUNDOFF_LIMITED:
      return "NLOPT_ROUNDOFF_LIMITED";
    case nlopt::FORCED_STOP:
      return "NLOPT_FORCED_STOP";
    case nlopt::FAILURE:
      return "NLOPT_FAILURE";
    case nlopt::INVALID_ARGS:
      return "NLOPT_INVALID_ARGS";
    case nlopt::OUT_OF_MEMORY:
      return "NLOPT_OUT_OF_MEMORY";
    default:
      return "NLOPT_UNKNOWN";
  }
}
}  // namespace

class Nlopt : public Optimizer {
 public:
  static void declareParameters(ParamBinder<Nlopt>& p) {
    std::vector<std::pair<std::string, nlopt::algorithm>> algorithms(kAlgorithms.begin(), kAlgorithms.end());
    p.choice("algorithm", &Nlopt::algorithm_, algorithms,
             "NLopt algorithm: local cobyla, bobyqa, neldermead, sbplx; global direct_l, crs2");
    p.add("max_evaluations", &Nlopt::max_eval_, "evaluation budget per step").range(1, 1000000);
    p.add("xtol_rel", &Nlopt::xtol_, "relative tolerance on the variables (0 disables)").range(0, 1);
    p.add("ftol_rel", &Nlopt::ftol_, "relative tolerance on the score (0 disables)").range(0, 1);
    p.add("half_extent_m", &Nlopt::half_, "search box: +- this around the best initial view, per axis")
        .range(1e-3, 100)
        .withUnit("m");
    p.add("initial_step_m", &Nlopt::step_, "first step of the local algorithms").range(1e-4, 10).withUnit("m");
    p.add("optimize_yaw", &Nlopt::yaw_, "also optimise the yaw (4 variables)");
    p.add("yaw_range_deg", &Nlopt::yaw_range_deg_, "with optimize_yaw: +- this around the seed's yaw")
        .range(0, 180)
        .withUnit("deg");
  }
  void configure(const PlanningContext& ctx, Scorer& scorer, const CollisionChecker& collision) override {
    scorer_ = &scorer;
    collision_ = &collision;
    yaw_range_ = deg2rad(yaw_range_deg_);
    checkBudget(double(max_eval_), ctx.budget().max_views_per_step, "nlopt", "views per step", "max_views_per_step",
                "lower optimizer.max_evaluations");
    for (const auto& [name, a] : kAlgorithms)
      if (a == algorithm_) algorithm_name_ = name;
    seed_source_ = ctx.seedFor(*this);
  }

  OptimizerResult optimize(const std::vector<View>& initial, const std::vector<double>& scores) override {
    OptimizerResult res;
    res.seed_index = bestIndex(scores);
    seed_ = initial[res.seed_index];
    res.best = seed_;
    res.best_score = scores[res.seed_index];
    result_ = &res;
    const unsigned dim = yaw_ ? 4 : 3;
    nlopt::opt opt(algorithm_, dim);
    // Variables are offsets from the seed view (metres, radians): bounds are symmetric.
    std::vector<double> lb(dim, -half_), ub(dim, half_), x(dim, 0.0), dx(dim, step_);
    if (yaw_) lb[3] = -yaw_range_, ub[3] = yaw_range_, dx[3] = std::min(yaw_range_, 0.2);
    opt.set_lower_bounds(lb);
    opt.set_upper_bounds(ub);
    opt.set_max_objective(&Nlopt::objective, this);
    opt.set_maxeval(max_eval_);
    if (xtol_ > 0) opt.set_xtol_rel(xtol_);
    if (ftol_ > 0) opt.set_ftol_rel(ftol_);
    opt.set_initial_step(dx);
    // CRS2 draws random points from NLopt's process-wide generator: seeded per step from the
    // mission's seed and this instance, so every mission (and step) is reproducible.
    nlopt::srand(seed_source_ + std::uint64_t(steps_++));
    double f = 0.0;
    std::string status;
    failure_ = nullptr;
    try {
      status = statusName(opt.optimize(x, f));
    } catch (const nlopt::roundoff_limited&) {
      status = "NLOPT_ROUNDOFF_LIMITED";
    } catch (const nlopt::forced_stop&) {
      status = "NLOPT_FORCED_STOP";
    } catch (const std::exception& e) {
      status = std::string("NLOPT_FAILURE (") + e.what() + ")";
    }
    result_ = nullptr;
    // NLopt's C++ wrapper turns what the objective throws into its own failure: a scorer's or
    // a collision checker's error is theirs to report, not a search that ended early.
    if (failure_) std::rethrow_exception(std::exchange(failure_, nullptr));
    res.message =
        "nlopt " + algorithm_name_ + ": " + status + " after " + std::to_string(res.evaluations) + " evaluations";
    return res;
  }

 private:
  static double objective(const std::vector<double>& x, std::vector<double>&, void* data) {
    auto* self = static_cast<Nlopt*>(data);
    try {
      return self->evaluate(x);
    } catch (...) {
      self->failure_ = std::current_exception();
      throw nlopt::forced_stop();
    }
  }
  double evaluate(const std::vector<double>& x) {
    OptimizerResult& res = *result_;
    View v = seed_;
    v.position_m += Eigen::Vector3d(x[0], x[1], x[2]);
    if (x.size() > 3) v.yaw_rad = wrapAngle(v.yaw_rad + x[3]);
    if (!collision_->isFree(v.position_m)) {
      res.evaluated.push_back({v, 0.0, ViewKind::Rejected, res.seed_index});
      return -1.0;  // the penalty: below every feasible score
    }
    const double s = scorer_->score(v);
    ++res.evaluations;
    res.evaluated.push_back({v, s, ViewKind::Sample, res.seed_index});
    if (s > res.best_score) res.best = v, res.best_score = s;
    return s;
  }

  Scorer* scorer_ = nullptr;
  const CollisionChecker* collision_ = nullptr;
  std::exception_ptr failure_;  // what the objective threw, rethrown once NLopt has stopped
  std::uint64_t seed_source_ = 1;
  int steps_ = 0;
  double yaw_range_deg_ = 45.0;
  std::string algorithm_name_ = "cobyla";
  nlopt::algorithm algorithm_ = nlopt::LN_COBYLA;
  int max_eval_ = 150;
  double xtol_ = 1e-3, ftol_ = 1e-5, half_ = 0.6, step_ = 0.1, yaw_range_ = 0.8;
  bool yaw_ = false;
  View seed_;
  OptimizerResult* result_ = nullptr;
};

}  // namespace vantage::optimizer

VANTAGE_EXPORT_OPTIMIZER(nlopt, vantage::optimizer::Nlopt,
                         "NLopt (COBYLA, BOBYQA, Nelder-Mead, Sbplx, DIRECT-L, CRS2) around the best initial view")
