// Baseline: no optimisation, the best initial view.
#include "vantage/roles/optimizer.hpp"

namespace vantage::optimizer {

class None : public Optimizer {
 public:
  static void declareParameters(ParamBinder<None>&) {}
  void configure(const PlanningContext&, Scorer&, const CollisionChecker&) override {}
  OptimizerResult optimize(const std::vector<View>& initial, const std::vector<double>& scores) override {
    OptimizerResult r;
    r.seed_index = bestIndex(scores);
    r.best = initial[r.seed_index];
    r.best_score = scores[r.seed_index];
    return r;
  }
};

}  // namespace vantage::optimizer

VANTAGE_EXPORT_OPTIMIZER(none, vantage::optimizer::None, "baseline: the best initial view")
