// Utility = gain - lambda * d, or gain * exp(-lambda * d): trades information for flight. d is the
// straight-line distance from the UAV's estimated position to the view, a lower bound of the path
// (planning every candidate would cost more than scoring it).
#include <cmath>

#include "vantage/roles/scorer.hpp"

namespace vantage::scorer {

class TravelCost : public Scorer {
 public:
  static void declareParameters(ParamBinder<TravelCost>& p) {
    p.plugin("inner", &TravelCost::inner_, "gaussian", "the scorer giving the information gain");
    p.choice("form", &TravelCost::exponential_, {{"difference", false}, {"exponential", true}},
             "difference: gain - lambda d; exponential: gain exp(-lambda d)");
    p.add("lambda", &TravelCost::lambda_, "cost per metre (difference: score units per m; exponential: 1/m)")
        .atLeast(0);
  }
  void configure(const PlanningContext& ctx) override { ctx_ = &ctx; }
  void scoreBatch(const std::vector<View>& views, std::vector<double>& scores) override {
    inner_->scoreBatch(views, scores);
    const Eigen::Vector3d here = ctx_->uavView().position_m;
    for (std::size_t i = 0; i < views.size(); ++i) {
      const double d = (views[i].position_m - here).norm();
      scores[i] = exponential_ ? scores[i] * std::exp(-lambda_ * d) : scores[i] - lambda_ * d;
    }
  }

 private:
  const PlanningContext* ctx_ = nullptr;
  std::shared_ptr<Scorer> inner_;
  bool exponential_ = true;
  double lambda_ = 0.5;
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(travel_cost, vantage::scorer::TravelCost,
                      "information gain traded against the distance to fly (difference or exponential)")
