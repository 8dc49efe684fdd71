// A well-formed test plugin: a scorer giving every view the same declared score.
#include "vantage/roles/scorer.hpp"

namespace {
class Constant : public vantage::Scorer {
 public:
  static void declareParameters(vantage::ParamBinder<Constant>& p) {
    p.add("value", &Constant::value_, "score of every view").range(0, 100);
  }
  void configure(const vantage::PlanningContext&) override {}
  void scoreBatch(const std::vector<vantage::View>& views, std::vector<double>& scores) override {
    for (std::size_t i = 0; i < views.size(); ++i) scores[i] = value_;
  }

 private:
  double value_ = 1.0;
};
}  // namespace

VANTAGE_EXPORT_SCORER(test_constant, Constant, "test: constant score")
