// Lab 3, the instructors' solution: compass search (Kolda, Lewis & Torczon 2003). Poll the six
// axis neighbours at the current step; move to the best one that improves, else halve the step;
// stop below min_step_m or at the evaluation budget.
#include <array>

#include "vantage/context.hpp"
#include "vantage/roles/optimizer.hpp"

namespace vantage::optimizer {

class LabCompassSearch : public Optimizer {
 public:
  static void declareParameters(ParamBinder<LabCompassSearch>& p) {
    p.add("step_m", &LabCompassSearch::step_, "first poll distance").range(1e-3, 10).withUnit("m");
    p.add("min_step_m", &LabCompassSearch::min_step_, "stop when the step falls below this")
        .range(1e-4, 10)
        .withUnit("m");
    p.add("max_evaluations", &LabCompassSearch::budget_, "views scored per step at most").range(1, 1000000);
  }
  void configure(const PlanningContext&, Scorer& scorer, const CollisionChecker& collision) override {
    scorer_ = &scorer;
    collision_ = &collision;
  }

  OptimizerResult optimize(const std::vector<View>& initial, const std::vector<double>& scores) override {
    OptimizerResult r;
    r.seed_index = bestIndex(scores);
    r.best = initial[std::size_t(r.seed_index)];
    r.best_score = scores[std::size_t(r.seed_index)];
    static const std::array<Eigen::Vector3d, 6> kAxes = {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0),
                                                         Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, -1, 0),
                                                         Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -1)};
    double step = step_;
    while (step >= min_step_ && r.evaluations < budget_) {
      std::vector<View> batch;
      for (const auto& axis : kAxes) {
        if (r.evaluations + batch.size() >= budget_) break;
        View v = r.best;
        v.position_m += step * axis;
        if (collision_->isFree(v.position_m))
          batch.push_back(v);
        else
          r.evaluated.push_back({v, 0.0, ViewKind::Rejected, r.seed_index});
      }
      std::vector<double> out(batch.size());
      if (!batch.empty()) scorer_->scoreBatch(batch, out);
      r.evaluations += batch.size();
      int best = -1;
      for (std::size_t i = 0; i < batch.size(); ++i) {
        r.evaluated.push_back({batch[i], out[i], ViewKind::Climb, r.seed_index});
        if (out[i] > r.best_score && (best < 0 || out[i] > out[std::size_t(best)])) best = int(i);
      }
      if (best >= 0) {
        r.best = batch[std::size_t(best)];
        r.best_score = out[std::size_t(best)];
      } else {
        step *= 0.5;
      }
    }
    return r;
  }

 private:
  Scorer* scorer_ = nullptr;
  const CollisionChecker* collision_ = nullptr;
  double step_ = 0.2, min_step_ = 0.0125;
  std::size_t budget_ = 500;
};

}  // namespace vantage::optimizer

VANTAGE_EXPORT_OPTIMIZER(lab_compass_search, vantage::optimizer::LabCompassSearch,
                         "lab 3: compass search (poll six axis neighbours, halve the step when none improves)")
