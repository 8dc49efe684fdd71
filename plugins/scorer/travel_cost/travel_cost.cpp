// Utility = gain - lambda * d, or gain * exp(-lambda * d): trades information for flight. d is the
// straight-line distance from the UAV's estimated position to the view, a lower bound of the path
// (planning every candidate would cost more than scoring it).
#include <cmath>

#include "vantage/context.hpp"
#include "vantage/errors.hpp"
#include "vantage/registry.hpp"
#include "vantage/roles/executor.hpp"
#include "vantage/roles/scorer.hpp"

namespace vantage::scorer {

class TravelCost : public Scorer {
 public:
  static ParamSchema declareParameters() {
    ParamSchema s;
    s.addPlugin("inner", int(Role::Scorer), "gaussian", "the scorer giving the information gain");
    s.addString("form", "exponential", "difference: gain - lambda d; exponential: gain exp(-lambda d)")
        .oneOf({"difference", "exponential"});
    s.addDouble("lambda", 0.5, "cost per metre (difference: score units per m; exponential: 1/m)").atLeast(0);
    return s;
  }

  void configure(MissionContext& ctx, const ParamSet& p) override {
    if (!ctx.registry) throw PluginError("travel_cost needs the plugin registry to build its inner scorer");
    if (!ctx.executor) throw PluginError("travel_cost needs the executor (the UAV's position)");
    ctx_ = &ctx;
    const NestedPlugin& inner = p.getPlugin("inner");
    inner_ = ctx.registry->create<Scorer>(Role::Scorer, inner.type);
    configurePlugin(*inner_, Role::Scorer, ctx, inner.params);
    exponential_ = p.getString("form") == "exponential";
    lambda_ = p.getDouble("lambda");
  }

  void scoreBatch(const std::vector<View>& views, std::vector<double>& scores) override {
    inner_->scoreBatch(views, scores);
    const Eigen::Vector3d here = ctx_->executor->currentView().position_m;
    for (std::size_t i = 0; i < views.size(); ++i) {
      const double d = (views[i].position_m - here).norm();
      scores[i] = exponential_ ? scores[i] * std::exp(-lambda_ * d) : scores[i] - lambda_ * d;
    }
  }

 private:
  MissionContext* ctx_ = nullptr;
  std::shared_ptr<Scorer> inner_;
  bool exponential_ = true;
  double lambda_ = 0.5;
};

}  // namespace vantage::scorer

VANTAGE_EXPORT_SCORER(travel_cost, vantage::scorer::TravelCost,
                      "information gain traded against the distance to fly (difference or exponential)")
