// Lab 3: an optimizer. Compass search: poll the six axis neighbours of the best view at the
// current step; move to the best one that improves, else halve the step. Read README.md first.
// Build, then grade: vantage lab check 3 --dir build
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
    // Start from the best initial view (bestIndex: the first of equal scores).
    r.seed_index = bestIndex(scores);
    r.best = initial[std::size_t(r.seed_index)];
    r.best_score = scores[std::size_t(r.seed_index)];
    // TODO(lab 3): the compass search of README.md, step 2:
    //   while step >= min_step_ and fewer than budget_ views were scored:
    //     the six neighbours r.best.position_m +- step along x, y, z (keep yaw and tilt);
    //     a neighbour the UAV cannot be at (collision_->isFree false) is never scored: record it
    //       in r.evaluated as ViewKind::Rejected;
    //     score the others in one batch (scorer_->scoreBatch), count them in r.evaluations and
    //       record each in r.evaluated (ViewKind::Climb, its score, r.seed_index);
    //     the best neighbour that beats r.best_score becomes r.best; if none does, halve step.
    (void)scorer_;
    (void)collision_;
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
