// Baseline: a budget of views sampled uniformly in a box around the best initial view (its
// orientation kept, optionally the yaw too), batch-scored; the best of them and the seed.
#include <random>

#include "vantage/context.hpp"
#include "vantage/errors.hpp"
#include "vantage/roles/optimizer.hpp"

namespace vantage::optimizer {

class RandomSearch : public Optimizer {
 public:
  static void declareParameters(ParamBinder<RandomSearch>& p) {
    p.add("budget", &RandomSearch::budget_, "views sampled per step").range(1, 10000000);
    p.add("half_extent_m", &RandomSearch::half_, "samples lie within +- this of the seed view per axis")
        .range(0, 100)
        .withUnit("m");
    p.add("yaw_range_deg", &RandomSearch::yaw_range_deg_, "yaw sampled within +- this of the seed's (0: kept)")
        .range(0, 180)
        .withUnit("deg");
  }
  void configure(const PlanningContext& ctx, Scorer& scorer, const CollisionChecker& collision) override {
    scorer_ = &scorer;
    collision_ = &collision;
    yaw_ = deg2rad(yaw_range_deg_);
    rng_ = ctx.rng(*this);
    checkBudget(double(budget_), ctx.budget().max_views_per_step, "random_search", "views per step",
                "max_views_per_step", "lower optimizer.budget");
  }
  OptimizerResult optimize(const std::vector<View>& initial, const std::vector<double>& scores) override {
    OptimizerResult r;
    r.seed_index = bestIndex(scores);
    r.best = initial[r.seed_index];
    r.best_score = scores[r.seed_index];
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<View> batch;
    for (std::size_t k = 0; k < budget_; ++k) {
      View v = r.best;
      v.position_m += half_ * drawVector(u, rng_);
      v.yaw_rad = wrapAngle(v.yaw_rad + yaw_ * u(rng_));
      if (collision_->isFree(v.position_m))
        batch.push_back(v);
      else
        r.evaluated.push_back({v, 0.0, ViewKind::Rejected, r.seed_index});
    }
    std::vector<double> out(batch.size());
    if (!batch.empty()) scorer_->scoreBatch(batch, out);
    r.evaluations = batch.size();
    for (std::size_t i = 0; i < batch.size(); ++i) {
      r.evaluated.push_back({batch[i], out[i], ViewKind::Sample, r.seed_index});
      if (out[i] > r.best_score) r.best = batch[i], r.best_score = out[i];
    }
    return r;
  }

 private:
  Scorer* scorer_ = nullptr;
  const CollisionChecker* collision_ = nullptr;
  std::size_t budget_ = 200;
  double half_ = 0.6, yaw_range_deg_ = 0.0, yaw_ = 0.0;
  std::mt19937_64 rng_;
};

}  // namespace vantage::optimizer

VANTAGE_EXPORT_OPTIMIZER(random_search, vantage::optimizer::RandomSearch,
                         "baseline: the best of a budget of uniformly sampled views around the best initial view")
